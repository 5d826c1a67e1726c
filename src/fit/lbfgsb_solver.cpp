#include "fit/lbfgsb_solver.h"

#include <limits>

#include <LBFGSB.h>

#include "common/errors.h"

namespace bodyspace::fit {

LbfgsbResult minimise_lbfgsb(const mesh::Points& source, const std::vector<std::pair<int, int>>& edges,
                             const std::function<std::vector<PointTerm>(const Transforms&)>& data,
                             const std::vector<PointTerm>& markers, double alpha, double beta, double gamma,
                             const Transforms& X0, int max_iterations, double tolerance) {
  const Eigen::Index rows = X0.rows();
  LbfgsbResult out;
  // The best point seen: a failing line search may leave x at a trial point.
  double best_e = std::numeric_limits<double>::infinity();
  Eigen::VectorXd best_x = Eigen::Map<const Eigen::VectorXd>(X0.data(), X0.size());
  auto f = [&](const Eigen::VectorXd& x, Eigen::VectorXd& grad) {
    ++out.evaluations;
    const Eigen::Map<const Transforms> X(x.data(), rows, 3);
    Transforms G = Transforms::Zero(rows, 3);
    double e = 0;
    if (alpha > 0) e += alpha * constraint_energy(data(X), source, X, &G, alpha);
    e += beta * smoothness_energy(edges, X, &G, beta);
    if (gamma > 0) e += gamma * constraint_energy(markers, source, X, &G, gamma);
    grad = Eigen::Map<const Eigen::VectorXd>(G.data(), G.size());
    if (e < best_e) {
      best_e = e;
      best_x = x;
    }
    return e;
  };
  LBFGSpp::LBFGSBParam<double> param;
  param.m = 10;
  param.max_iterations = max_iterations;
  param.epsilon = 1e-8;
  param.epsilon_rel = 1e-8;
  // Stop on a relative fall of E below `tolerance` over 10 iterations: correspondences that
  // are re-found at every evaluation make E only piecewise smooth, so gradient tests alone
  // would run on.
  param.past = 10;
  param.delta = tolerance * 1e-3;
  param.max_linesearch = 40;
  LBFGSpp::LBFGSBSolver<double> solver(param);
  // The transforms are unbounded; L-BFGS-B takes bounds, so give it ones that never bind.
  const Eigen::VectorXd lb = Eigen::VectorXd::Constant(X0.size(), -1e12), ub = Eigen::VectorXd::Constant(X0.size(), 1e12);
  Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(X0.data(), X0.size());
  double fx = 0;
  try {
    out.iterations = solver.minimize(f, x, fx, lb, ub);
  } catch (const std::exception& e) {
    // LBFGSpp throws when the line search fails, which is how it ends once it can no
    // longer improve; the best point seen is kept below.
    out.stopped = e.what();
  }
  out.X = Eigen::Map<const Transforms>(best_x.data(), rows, 3);
  return out;
}

}  // namespace bodyspace::fit
