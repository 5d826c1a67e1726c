// Non-negative least squares, min ||A x - b|| with x >= 0 (Lawson & Hanson's active-set
// method, "Solving Least Squares Problems", 1974, ch. 23): the solutions are sparse, which
// is what a joint regressor over many candidate vertices wants.
#pragma once
#include <Eigen/Core>

namespace bodyspace::transfer {

/// \pre A.rows() == b.size(). Stops after `max_iterations` outer steps (3 x columns if 0).
Eigen::VectorXd nnls(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, int max_iterations = 0);

}  // namespace bodyspace::transfer
