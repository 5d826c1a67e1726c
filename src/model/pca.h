// The PCA of a shape model, by the method the data calls for: the exact Gram method while the
// bodies fit in memory and are few, the randomized streamed method beyond (see PcaMethod).
#pragma once
#include <string>

#include <Eigen/Core>

#include "model/body_source.h"
#include "model/shape_model.h"

namespace bodyspace::model {

/// automatic's limits for the exact method: the bodies held at once (the Gram method's m x 3n
/// matrix) and their count (its cost grows as m^2 3n against the randomized method's m 3n l).
constexpr std::size_t kGramBytes = std::size_t{1} << 30;
constexpr Eigen::Index kGramMaxBodies = 2000;

/// The method `options` resolves to for m bodies of dimension d.
PcaMethod resolve_pca_method(Eigen::Index m, Eigen::Index d, const PcaOptions& options);
/// "exact (Gram matrix by BLAS, eigenpairs by Spectra)" or "randomized (oversampling 10, 3
/// power iterations, seed 1; streamed in blocks)": what `model show` and EXPLAIN print.
std::string describe_pca_method(PcaMethod method, const PcaOptions& options);
/// "gram" / "randomized" / "automatic", and back (Error(usage) for another word).
std::string pca_method_name(PcaMethod method);
PcaMethod parse_pca_method(const std::string& name);

struct PcaResult {
  body::ShapeModel model;
  Eigen::MatrixXd training_weights;  ///< m x k, when asked for
  PcaMethod method = PcaMethod::gram;  ///< the one that ran
};

/// The model of the source's bodies. With components == 0 the randomized method finds up to
/// min(m - 1, kMaxRandomizedByVariance) components and keeps the fewest that hold the
/// variance fraction. \throw Error(usage) as build_model and randomized_model do, and when a
/// variance fraction needs more components than that.
PcaResult principal_components(const BodySource& bodies, const PcaOptions& options, bool want_training_weights);
constexpr int kMaxRandomizedByVariance = 100;

}  // namespace bodyspace::model
