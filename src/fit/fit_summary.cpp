#include "fit/fit_summary.h"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "common/errors.h"

namespace bodyspace::fit {

std::string_view to_string(Termination t) {
  switch (t) {
    case Termination::solved:
      return "solved";
    case Termination::converged:
      return "converged";
    case Termination::settled:
      return "settled";
    case Termination::iteration_limit:
      return "iteration limit";
    case Termination::line_search:
      return "line search";
    case Termination::cancelled:
      return "cancelled";
  }
  return "unknown";
}

int FitSummary::vertices_filled() const {
  int filled = 0;
  for (Eigen::Index i = 0; i < data_weights.size(); ++i) filled += data_weights(i) == 0;
  return filled;
}

nlohmann::ordered_json FitSummary::to_json() const {
  nlohmann::ordered_json j;
  j["solver"] = solver == SolverKind::lbfgsb ? "lbfgsb" : "fast";
  j["termination"] = std::string(to_string(termination));
  j["seconds"] = seconds;
  j["scan_preparation_s"] = scan_preparation_s;
  j["markers_used"] = markers_used;
  const int filled = vertices_filled();
  j["vertices_filled_from_template"] = filled;
  j["filled_from_template"] =
      static_cast<double>(filled) / static_cast<double>(std::max<Eigen::Index>(1, data_weights.size()));
  j["stages"] = nlohmann::ordered_json::array();
  for (const StageSummary& s : stages) {
    nlohmann::ordered_json st{{"resolution", s.stage.resolution == Resolution::low ? "low" : "high"},
                              {"alpha", s.stage.alpha},
                              {"beta", s.stage.beta},
                              {"gamma", s.stage.gamma},
                              {"termination", std::string(to_string(s.termination))},
                              {"iterations", s.iterations},
                              {"energy", s.energy},
                              {"data", s.terms.data},
                              {"smoothness", s.terms.smooth},
                              {"markers", s.terms.markers},
                              {"seconds", s.seconds},
                              {"closest_points_s", s.closest_points_s},
                              {"assembly_s", s.assembly_s},
                              {"factorize_s", s.factorize_s},
                              {"solve_s", s.solve_s},
                              {"factorizations", s.factorizations},
                              {"flipped_before_guard", s.flipped_before_guard},
                              {"flipped", s.flipped},
                              {"masked_by_guard", s.masked}};
    if (!s.detail.empty()) st["detail"] = s.detail;
    j["stages"].push_back(std::move(st));
  }
  return j;
}

void throw_if_cancelled(Termination t) {
  if (t == Termination::cancelled) throw_usage("the fit was cancelled");
}

}  // namespace bodyspace::fit
