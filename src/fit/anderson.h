// Anderson acceleration of a fixed-point iteration u <- G(u) (Walker & Ni 2011): the next
// iterate is the combination of the last m images of G that best cancels their residuals.
// The registration's alternation (solve with correspondences fixed, then find them again)
// converges linearly and slowly along the surface; this makes it fast (as in AA-ICP).
#pragma once
#include <deque>

#include <Eigen/Core>

namespace bodyspace::fit {

class AndersonAccelerator {
 public:
  explicit AndersonAccelerator(int memory = 6) : memory_(memory) {}

  /// Given the iterate u and its image g = G(u), returns the accelerated next iterate.
  Eigen::VectorXd next(const Eigen::VectorXd& u, const Eigen::VectorXd& g);
  /// Forgets the history (after a rejected step).
  void reset();

 private:
  int memory_;
  Eigen::VectorXd last_g_, last_f_;
  std::deque<Eigen::VectorXd> dg_, df_;
};

}  // namespace bodyspace::fit
