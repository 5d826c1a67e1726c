// One nonlinear least-squares solver for the articulated body (Ceres' Levenberg-Marquardt,
// analytic Jacobians): global rotation and translation, joint rotations and shape weights,
// against point targets under robust losses, and a Gaussian prior on shape (the model's
// variances) and pose. Marker-only fits, markerless fits and the prior of the non-rigid
// registration all state their problem as point terms for it.
#pragma once
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "fit/fit_summary.h"
#include "fit/point_term.h"
#include "match/articulated_body.h"

namespace bodyspace::match {

/// The terms are fit's (fit/point_term.h): the registration and the articulated body draw
/// points to targets in one currency.
using fit::PointTerm;
using fit::marker_term;
using fit::surface_term;

enum class Loss { squared, huber, cauchy };

/// A group of terms sharing one robust loss (its scale in residual units: sigmas).
struct TermGroup {
  std::vector<PointTerm> terms;
  Loss loss = Loss::huber;
  double loss_scale = 3;
};

struct SolveOptions {
  double pose_sigma_rad = 0.35;  ///< prior on each joint rotation component (about 20 degrees)
  double shape_prior = 1;        ///< multiplies the shape prior sum p_j^2 / var_j
  bool solve_pose = true;        ///< false: joints held at their rotations
  bool solve_shape = true;       ///< false: shape weights held
  int free_components = -1;      ///< shape weights beyond this many are held (-1: none held)
  bool solve_rotation = true;    ///< false: the global rotation held
  bool solve_scale = false;      ///< true: a global scale too (for a shape space without size, the template alone)
  int max_iterations = 25;
  /// Ceres' stopping tolerances: a relative change of the cost, and of the parameters.
  double function_tolerance = 1e-7, parameter_tolerance = 1e-8;
  int threads = 1;
  std::function<bool()> cancelled;  ///< polled each iteration; true stops (Termination::cancelled)
};

struct SolveSummary {
  double initial_cost = 0, final_cost = 0;  ///< Ceres' 0.5 * sum of robustified squared residuals
  int iterations = 0;
  /// converged, iteration_limit, or cancelled (p is then where the solver had got to): the
  /// registration's rule, one for every fit.
  fit::Termination termination = fit::Termination::converged;
};

/// Moves `p` to the least cost of the groups plus the prior.
SolveSummary solve_body(const ArticulatedBody& body, BodyParameters& p, const std::vector<TermGroup>& groups, const SolveOptions& options);

/// The prior's cost at p (the same 0.5 * sum of squares).
double prior_cost(const ArticulatedBody& body, const BodyParameters& p, const SolveOptions& options);

}  // namespace bodyspace::match
