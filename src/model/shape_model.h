// PCA shape models (Allen et al. 2003, section 4.1): bodies in template topology stacked as
// 3n-vectors; the mean, the leading k principal components and their variances.
//
// With m bodies of 3n coordinates (m << 3n), the components come from the m x m Gram
// matrix of the centred data: its leading eigenvectors V (Spectra) give U = Xc^T V / sqrt(l).
// The Gram matrix is one BLAS syrk; the full data matrix is never decomposed.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "body/shape_model.h"
#include "mesh/mesh.h"

namespace bodyspace::model {

/// How the components are found. gram: exact, from the m x m Gram matrix of all the bodies
/// held at once (m x 3n doubles: 3.2 GB for 10,000 bodies). randomized: a randomized block
/// subspace iteration (Halko, Martinsson & Tropp 2011) over blocks of bodies read from a
/// model::BodySource, holding 3n x (k + oversampling) numbers and one block.
/// automatic: gram while the bodies fit kGramBytes and m <= kGramMaxBodies, else randomized.
enum class PcaMethod { automatic, gram, randomized };

struct PcaOptions {
  int components = 0;              ///< k; 0: by variance_fraction
  double variance_fraction = 0.95; ///< when components == 0: the fewest that keep this much
  int threads = 0;
  PcaMethod method = PcaMethod::automatic;
  // The randomized method's settings (see model/randomized_pca.h).
  int oversampling = 10;           ///< directions beyond k carried through the iteration
  int power_iterations = 3;        ///< passes over the bodies beyond the first
  std::uint64_t seed = 1;          ///< of the random start: the same seed, the same model
  bool progress = false;           ///< show the passes on a terminal
};

/// The model of the rows of `bodies`.
/// \throw Error(usage) with fewer than 2 bodies, or k larger than m - 1 (what the data can
/// give), or a fraction outside (0, 1].
body::ShapeModel build_model(const body::BodyMatrix& bodies, const PcaOptions& options = {});
/// The same, centring `bodies` in place (they are left centred: a 1000-body matrix is 300 MB,
/// and a copy costs more than the PCA); `training_weights` (m x k) receives the bodies' weights.
body::ShapeModel build_model_in_place(body::BodyMatrix& bodies, const PcaOptions& options = {}, Eigen::MatrixXd* training_weights = nullptr);

/// Gram matrix of the centred rows, (X - 1 mu^T)(X - 1 mu^T)^T, and the mean mu.
Eigen::MatrixXd centred_gram(const body::BodyMatrix& bodies, Eigen::VectorXd& mean);

}  // namespace bodyspace::model
