#include "fit/marker_warp.h"

#include <Eigen/Dense>

#include "common/errors.h"

namespace bodyspace::fit {

ThinPlateWarp::ThinPlateWarp(const mesh::Points& from, const mesh::Points& to, double smoothing) : centres_(from) {
  const auto n = from.rows();
  if (n < 4 || to.rows() != n) throw_input("a marker warp needs at least 4 markers, got " + std::to_string(n));
  // [K + s I  P] [w]   [to]
  // [P^T      0] [a] = [0 ]   with K_ij = |c_i - c_j| and P = [c 1].
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n + 4, n + 4);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) A(i, j) = (from.row(i) - from.row(j)).norm();
    A(i, i) -= smoothing;  // -|r| is the conditionally positive definite kernel: smoothing enters with its sign
    A.block<1, 3>(i, n) = from.row(i);
    A(i, n + 3) = 1;
  }
  A.block(n, 0, 4, n) = A.block(0, n, n, 4).transpose();
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n + 4, 3);
  rhs.topRows(n) = to;
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(A);
  if (lu.rank() < n + 4) throw_input("the markers lie in a plane or repeat: no warp through them");
  const Eigen::MatrixXd x = lu.solve(rhs);
  kernel_weights_ = x.topRows(n);
  affine_ = x.bottomRows(4);
}

mesh::Points ThinPlateWarp::apply(const mesh::Points& points) const {
  mesh::Points out(points.rows(), 3);
  for (Eigen::Index v = 0; v < points.rows(); ++v) {
    Eigen::RowVector3d p = points.row(v) * affine_.topRows<3>() + affine_.row(3);
    for (Eigen::Index k = 0; k < centres_.rows(); ++k) p += (points.row(v) - centres_.row(k)).norm() * kernel_weights_.row(k);
    out.row(v) = p;
  }
  return out;
}

}  // namespace bodyspace::fit
