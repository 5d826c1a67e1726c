#include "fit/fit_options.h"

#include <cmath>
#include <sstream>

#include "common/errors.h"

namespace bodyspace::fit {
namespace {
template <typename T>
void require(bool ok, const char* field, const char* rule, T value) {
  if (ok) return;
  std::ostringstream msg;
  msg << "FitOptions." << field << " must be " << rule << ", got " << value;
  throw_usage(msg.str());
}
}  // namespace

void FitOptions::validate() const {
  require(std::isfinite(units_per_metre) && units_per_metre > 0, "units_per_metre", "> 0", units_per_metre);
  require(std::isfinite(max_distance_m) && max_distance_m > 0, "max_distance_m", "> 0", max_distance_m);
  require(std::isfinite(full_confidence) && full_confidence > 0, "full_confidence", "> 0", full_confidence);
  require(std::isfinite(region_taper_m) && region_taper_m >= 0, "region_taper_m", ">= 0", region_taper_m);
  require(std::isfinite(fold_radius_m) && fold_radius_m >= 0, "fold_radius_m", ">= 0", fold_radius_m);
  require(flip_guard_rings >= -1, "flip_guard_rings", ">= -1 (-1: off)", flip_guard_rings);
  require(flip_guard_rounds >= 0, "flip_guard_rounds", ">= 0", flip_guard_rounds);
  require(std::isfinite(marker_warp_smoothing) && marker_warp_smoothing >= 0, "marker_warp_smoothing", ">= 0",
          marker_warp_smoothing);
  require(tolerance > 0 && tolerance < 1, "tolerance", "in (0, 1)", tolerance);
  require(std::isfinite(min_step_m) && min_step_m >= 0, "min_step_m", ">= 0", min_step_m);
  require(threads >= 0, "threads", ">= 0 (0: one a core)", threads);
  try {
    schedule.validate("FitOptions.schedule");
  } catch (const Error& e) {
    throw Error(ErrorKind::usage, e.what());
  }
}

}  // namespace bodyspace::fit
