// The paper's optimiser: L-BFGS-B over all 12n unknowns at once, re-finding the closest
// points at every evaluation of the energy (Allen et al. 2003 used Zhu et al.'s L-BFGS-B).
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "fit/energy.h"

namespace bodyspace::fit {

struct LbfgsbResult {
  Transforms X;
  int iterations = 0;
  int evaluations = 0;
  std::string stopped;  ///< empty when L-BFGS-B's own test ended it; else the line search's complaint
};

/// Minimises alpha*data(X) + beta*smooth(X) + gamma*markers(X) from X0, where `data`
/// rebuilds the data constraints for a given X (the correspondences) each evaluation.
LbfgsbResult minimise_lbfgsb(const mesh::Points& source, const std::vector<std::pair<int, int>>& edges,
                             const std::function<std::vector<PointTerm>(const Transforms&)>& data,
                             const std::vector<PointTerm>& markers, double alpha, double beta, double gamma,
                             const Transforms& X0, int max_iterations, double tolerance);

}  // namespace bodyspace::fit
