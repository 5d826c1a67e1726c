#include "body/shape_model.h"

#include <cstring>
#include <string>

#include "common/errors.h"

namespace bodyspace::body {

Eigen::RowVectorXd as_row(const mesh::Points& body) { return Eigen::Map<const Eigen::RowVectorXd>(body.data(), body.size()); }

mesh::Points as_body(const Eigen::Ref<const Eigen::VectorXd>& c) {
  mesh::Points p(c.size() / 3, 3);
  std::memcpy(p.data(), c.data(), sizeof(double) * static_cast<size_t>(c.size()));
  return p;
}

mesh::Points ShapeModel::body(const Eigen::VectorXd& weights) const {
  if (weights.size() > components.cols())
    throw_usage(std::to_string(weights.size()) + " weights for a model of " + std::to_string(components.cols()) + " components");
  const Eigen::VectorXd x = mean + components.leftCols(weights.size()) * weights;
  return as_body(x);
}

Eigen::VectorXd ShapeModel::project(const mesh::Points& b) const {
  if (b.size() != mean.size())
    throw_usage("a body of " + std::to_string(b.rows()) + " vertices does not fit a model of " + std::to_string(vertex_count()));
  const Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(b.data(), b.size());
  return components.transpose() * (x - mean);
}

}  // namespace bodyspace::body
