// PCA of bodies that do not fit in memory: a randomized block subspace iteration (Halko,
// Martinsson & Tropp, "Finding structure with randomness", SIAM Review 2011, algorithms 4.4
// and 5.1, in the row space).
//
// With C = Xc^T Xc the (never formed) 3n x 3n scatter of the centred bodies, and l = k + p:
//   Q = orth(Omega), Omega a seeded Gaussian 3n x l;
//   q times: W = C Q (one pass over the bodies: per block, Z = Xb Q, W += Xb^T Z); Q = orth(W);
//   a last pass gives W = C Q and H = Q^T W (l x l); H = V L V^T gives the components Q V and
//   the variances L / (m - 1) (Rayleigh-Ritz), and the training weights Xc Q V.
// Each pass costs 4 m 3n l flops (two BLAS GEMMs a block) and one read of every body; memory is
// 3n x l twice, the block, and m x l for the training weights. The bodies are centred on the
// first block's mean as they are read, and the exact mean's correction is applied to W after
// each pass (C = X'^T X' - m d d^T for the shift d), so nothing is read twice in a pass.
// Accuracy: the error in component i shrinks as (lambda_{l+1} / lambda_i)^(2q+1); body shape
// spectra fall fast, and the tests hold the leading 30 of 50 variances to 0.5 % of the exact
// Gram method's and the subspaces to within 1 degree (p = 10, q = 3).
#pragma once
#include <Eigen/Core>

#include "model/body_source.h"
#include "model/shape_model.h"

namespace bodyspace::model {

/// The model of `bodies` with options.components components (> 0) by the randomized method;
/// `training_weights`, when given, receives the bodies' weights (m x k).
/// \throw Error(usage) with fewer than 2 bodies, k outside [1, m - 1], a negative
/// oversampling or iteration count, or a coordinate that is not finite (naming the row).
body::ShapeModel randomized_model(const BodySource& bodies, const PcaOptions& options, Eigen::MatrixXd* training_weights = nullptr);

}  // namespace bodyspace::model
