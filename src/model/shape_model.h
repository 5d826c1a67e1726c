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

#include "mesh/mesh.h"

namespace bodyspace::model {

/// Bodies as rows: m x 3n, each row x0 y0 z0 x1 ... (the row-major layout of mesh::Points).
using BodyMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct ShapeModel {
  Eigen::VectorXd mean;        ///< 3n
  Eigen::MatrixXd components;  ///< 3n x k, orthonormal columns, by decreasing variance
  Eigen::VectorXd variances;   ///< k: sigma_i^2 (sample variance along each component, metres^2)
  double total_variance = 0;   ///< of the training data (all components), for compactness
  int training_count = 0;

  int vertex_count() const { return static_cast<int>(mean.size() / 3); }
  int component_count() const { return static_cast<int>(components.cols()); }
  /// A body from PCA weights (the first weights.size() components; the rest 0).
  mesh::Points body(const Eigen::VectorXd& weights) const;
  /// The weights of a body: U^T (x - mean), all components.
  Eigen::VectorXd project(const mesh::Points& body) const;
};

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
ShapeModel build_model(const BodyMatrix& bodies, const PcaOptions& options = {});
/// The same, centring `bodies` in place (they are left centred: a 1000-body matrix is 300 MB,
/// and a copy costs more than the PCA); `training_weights` (m x k) receives the bodies' weights.
ShapeModel build_model_in_place(BodyMatrix& bodies, const PcaOptions& options = {}, Eigen::MatrixXd* training_weights = nullptr);

/// Gram matrix of the centred rows, (X - 1 mu^T)(X - 1 mu^T)^T, and the mean mu.
Eigen::MatrixXd centred_gram(const BodyMatrix& bodies, Eigen::VectorXd& mean);

/// A body as a row vector (3n) and back.
Eigen::RowVectorXd as_row(const mesh::Points& body);
mesh::Points as_body(const Eigen::Ref<const Eigen::VectorXd>& coordinates);

}  // namespace bodyspace::model
