#include "fit/point_term.h"

#include <cmath>

namespace bodyspace::fit {

Eigen::Matrix3d PointTerm::metric() const {
  const double s = std::sqrt(weight);
  if (isotropic()) return s * Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d nn = normal.transpose() * normal;
  return s * (nn + tangential * (Eigen::Matrix3d::Identity() - nn));
}

PointTerm marker_term(int vertex, const Eigen::Vector3d& position, double sigma_m) {
  PointTerm t;
  t.vertex[0] = vertex;
  t.target = position.transpose();
  t.weight = 1 / (sigma_m * sigma_m);
  return t;
}

PointTerm surface_term(const int* vertices, const double* coeffs, int count, const Eigen::Vector3d& target,
                       const Eigen::Vector3d& normal, double sigma_m, double tangential) {
  PointTerm t;
  t.count = count;
  for (int i = 0; i < count; ++i) t.vertex[i] = vertices[i], t.coeff[i] = coeffs[i];
  t.target = target.transpose();
  t.weight = 1 / (sigma_m * sigma_m);
  t.normal = normal.transpose();
  t.tangential = tangential;
  return t;
}

}  // namespace bodyspace::fit
