#include "fit/energy.h"

namespace bodyspace::fit {

Transforms identity_transforms(int n) {
  Transforms X = Transforms::Zero(4 * n, 3);
  for (int i = 0; i < n; ++i) X.block<3, 3>(4 * i, 0).setIdentity();
  return X;
}

mesh::Points apply_transforms(const mesh::Points& source, const Transforms& X) {
  mesh::Points p(source.rows(), 3);
  for (Eigen::Index i = 0; i < source.rows(); ++i)
    p.row(i) = source.row(i) * X.block<3, 3>(4 * i, 0) + X.row(4 * i + 3);
  return p;
}

double constraint_energy(const std::vector<PointTerm>& constraints, const mesh::Points& source, const Transforms& X,
                         Transforms* gradient, double scale) {
  double e = 0;
  for (const PointTerm& c : constraints) {
    if (c.weight == 0) continue;
    Eigen::RowVector3d r = -c.target;
    for (int k = 0; k < c.count; ++k) {
      const int j = c.vertex[k];
      r += c.coeff[k] * (source.row(j) * X.block<3, 3>(4 * j, 0) + X.row(4 * j + 3));
    }
    e += c.weight * r.squaredNorm();
    if (gradient)
      for (int k = 0; k < c.count; ++k) {
        const int j = c.vertex[k];
        const double f = 2.0 * scale * c.weight * c.coeff[k];
        gradient->block<3, 3>(4 * j, 0) += f * source.row(j).transpose() * r;
        gradient->row(4 * j + 3) += f * r;
      }
  }
  return e;
}

double smoothness_energy(const std::vector<std::pair<int, int>>& edges, const Transforms& X, Transforms* gradient, double scale) {
  double e = 0;
  for (const auto& [i, j] : edges) {
    const Eigen::Matrix<double, 4, 3> d = X.block<4, 3>(4 * i, 0) - X.block<4, 3>(4 * j, 0);
    e += d.squaredNorm();
    if (gradient) {
      gradient->block<4, 3>(4 * i, 0) += 2.0 * scale * d;
      gradient->block<4, 3>(4 * j, 0) -= 2.0 * scale * d;
    }
  }
  return e;
}

}  // namespace bodyspace::fit
