// What a registration reports: the fitted body, and per stage why it stopped and where the
// time went (Ceres-style: an outcome is a value with a reason, one JSON form for every
// caller: the CLI's report, the import's stored metrics, the benchmark).
#pragma once
#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "fit/energy.h"
#include "fit/fit_options.h"
#include "fit/schedule.h"
#include "mesh/mesh.h"

namespace bodyspace::fit {

/// Why a stage (or the fit) ended.
enum class Termination {
  solved,           ///< no data term: one solve is the minimum
  converged,        ///< a renewal of the correspondences' weights no longer lowered E
  settled,          ///< a step moved the vertices by less than FitOptions::min_step_m
  iteration_limit,  ///< the stage's max_iterations ran out
  line_search,      ///< L-BFGS-B stopped on its line search (see StageSummary::detail)
  cancelled,        ///< FitControl::cancelled asked to stop; the positions are where it was
};

/// "solved", "converged", ... as printed and stored.
std::string_view to_string(Termination t);

/// The one cancellation rule: every fit (the registration, the articulated body's) reports a
/// cancel as Termination::cancelled with the body it had reached; a caller that needs a whole
/// fit (a model-based fit, a table function) turns it into Error(usage) "the fit was cancelled"
/// with this. \throw Error(usage) when t is cancelled.
void throw_if_cancelled(Termination t);

struct StageSummary {
  Stage stage;
  Termination termination = Termination::iteration_limit;
  std::string detail;  ///< L-BFGS-B: evaluations and its own message; else empty
  int iterations = 0;
  EnergyTerms terms;  ///< at the end of the stage (data with fresh correspondences)
  double energy = 0;  ///< alpha*data + beta*smooth + gamma*markers
  double seconds = 0;
  double closest_points_s = 0, assembly_s = 0, factorize_s = 0, solve_s = 0;
  int flipped_before_guard = 0;  ///< flipped triangles (against the template) when the stage's iterations ended
  int flipped = 0;               ///< after the flip guard
  int masked = 0;                ///< vertices the flip guard switched off in this stage
  int factorizations = 0;        ///< fast solver: numeric factorisations (one per weight renewal)
};

struct FitSummary {
  mesh::Points positions;        ///< the fitted body, template topology, metres
  Eigen::VectorXd data_weights;  ///< per template vertex at the end (0: filled from the template)
  std::vector<StageSummary> stages;
  SolverKind solver = SolverKind::fast;
  Termination termination = Termination::converged;  ///< the last stage's, or cancelled
  double seconds = 0;                                ///< this fit, without the registration's one-time preparation
  double scan_preparation_s = 0;                     ///< of which: the scan's BVHs and its smoothed copy
  int markers_used = 0;

  int vertices_filled() const;  ///< data weight 0 at the end
  /// The one JSON form: {"solver", "termination", "seconds", "markers_used",
  /// "vertices_filled_from_template", "filled_from_template" (a fraction), "stages": [...]}.
  nlohmann::ordered_json to_json() const;
};

}  // namespace bodyspace::fit
