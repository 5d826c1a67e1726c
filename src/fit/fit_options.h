// What a registration is asked to do: the schedule, the solver and the method's parameters,
// with their defaults and why (Ceres-style options that validate themselves).
#pragma once
#include <filesystem>

#include "common/cache_folder.h"
#include "fit/schedule.h"

namespace bodyspace::fit {

enum class SolverKind { fast, lbfgsb };

struct FitOptions {
  Schedule schedule = Schedule::paper();
  SolverKind solver = SolverKind::fast;
  double max_distance_m = 0.10;  ///< correspondences farther than this do not count (the paper's 10 cm)
  double full_confidence = 0.2;  ///< scan confidence 0..0.2 maps to data weight 0..1
  /// Poor-region factors rise from 0 to 1 over this distance inside the region's border. Short:
  /// the regions are small folded parts (ears, lips, eyelids), and partial data weight on them
  /// crumples their folds (measured: 2 cm -> 5 mm took the flipped triangles from ~500 to ~360).
  double region_taper_m = 0.005;
  /// Inside poor regions, vertices this close in space (template coordinates) are tied by the
  /// smoothness term as if they shared an edge, so a fold's layers move together (see
  /// fold_edges.h); 0: the paper's template edges alone.
  double fold_radius_m = 0.005;
  /// After each stage with data, vertices of flipped triangles (against the template) and this
  /// many rings of neighbours lose their data term for the rest of the resolution and the
  /// transforms are solved again, up to `flip_guard_rounds` times; -1: off (the paper's method).
  int flip_guard_rings = 2;
  int flip_guard_rounds = 4;
  bool use_markers = true;  ///< false: start from the template as it is (it must be close)
  /// Warp the template through the markers by a thin-plate spline before the schedule
  /// (false: the paper's similarity alone). See marker_warp.h for why.
  bool marker_warp = true;
  double marker_warp_smoothing = 0;  ///< the spline's smoothing, in working units (see units_per_metre)
  /// The unit the energy is evaluated in, per metre: millimetres (CAESAR's unit, in which
  /// the paper's weights were chosen). It sets the balance between the smoothness of the
  /// transforms' linear parts (unitless) and their translations (lengths).
  double units_per_metre = 1000.0;
  double tolerance = 1e-4;  ///< a stage stops when an iteration lowers E by less than this fraction
  /// ... or (fast solver) moves the vertices by less than this on average: on a noisy scan
  /// E keeps falling by percents while the vertices creep by micrometres.
  double min_step_m = 1e-5;
  int threads = 0;  ///< closest-point threads; 0: one a core
  /// Where the template's decimation (the low resolution) is remembered between runs
  /// (mesh/decimation_cache.h); empty: made afresh each time. It changes no result.
  std::filesystem::path cache_folder = bodyspace::cache_folder();

  /// \throw Error(usage) naming the field at fault and its value (e.g. "FitOptions.max_distance_m
  ///        must be > 0, got -1"), or the schedule's stage.
  void validate() const;
};

}  // namespace bodyspace::fit
