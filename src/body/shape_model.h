// A shape model as data: the mean body, the principal components and their variances
// (Allen et al. 2003, section 4.1), and bodies as rows of a matrix. model/ builds one (PCA) and
// works with it; store/ keeps it. A body in template topology is its positions alone.
#pragma once
#include <Eigen/Core>

#include "mesh/mesh.h"

namespace bodyspace::body {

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

/// A body as a row vector (3n) and back.
Eigen::RowVectorXd as_row(const mesh::Points& body);
mesh::Points as_body(const Eigen::Ref<const Eigen::VectorXd>& coordinates);

}  // namespace bodyspace::body
