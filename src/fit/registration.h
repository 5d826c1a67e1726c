// Template-based non-rigid registration (Allen, Curless & Popovic 2003, section 3): one
// affine transform per template vertex, minimising alpha*Ed + beta*Es + gamma*Em over a
// schedule of weights at two resolutions, holes filled from the template.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "body/landmarks.h"
#include "fit/energy.h"
#include "fit/schedule.h"
#include "mesh/mesh.h"
#include "scan/markers.h"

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
  bool use_markers = true;       ///< false: start from the template as it is (it must be close)
  /// Warp the template through the markers by a thin-plate spline before the schedule
  /// (false: the paper's similarity alone). See marker_warp.h for why.
  bool marker_warp = true;
  double marker_warp_smoothing = 0;  ///< the spline's smoothing, in working units (see units_per_metre)
  /// The unit the energy is evaluated in, per metre: millimetres (CAESAR's unit, in which
  /// the paper's weights were chosen). It sets the balance between the smoothness of the
  /// transforms' linear parts (unitless) and their translations (lengths).
  double units_per_metre = 1000.0;
  double tolerance = 1e-4;       ///< a stage stops when an iteration lowers E by less than this fraction
  /// ... or (fast solver) moves the vertices by less than this on average: on a noisy scan
  /// E keeps falling by percents while the vertices creep by micrometres.
  double min_step_m = 1e-5;
  int threads = 0;
};

struct StageReport {
  Stage stage;
  int iterations = 0;
  EnergyTerms terms;             ///< at the end of the stage (data with fresh correspondences)
  double energy = 0;             ///< alpha*data + beta*smooth + gamma*markers
  double seconds = 0;
  double closest_points_s = 0, assembly_s = 0, factorize_s = 0, solve_s = 0;
  int flipped_before_guard = 0;  ///< flipped triangles (against the template) when the stage's iterations ended
  int flipped = 0;               ///< after the flip guard
  int masked = 0;                ///< vertices the flip guard switched off in this stage
  int factorizations = 0;        ///< fast solver: numeric factorisations (one per weight renewal)
  std::string stopped;           ///< why the stage ended
};

struct FitResult {
  mesh::Points positions;        ///< the fitted body, template topology, metres
  Eigen::VectorXd data_weights;  ///< per template vertex at the end (0: filled from the template)
  std::vector<StageReport> stages;
  double seconds = 0;
  int markers_used = 0;
};

struct FitInput {
  const mesh::Points* template_positions = nullptr;  ///< metres
  const mesh::Triangles* template_triangles = nullptr;
  const std::vector<body::Landmark>* landmarks = nullptr;
  const mesh::Mesh* scan = nullptr;                  ///< metres; confidence used when present
  const std::vector<scan::Marker>* markers = nullptr;
  std::vector<int> poor_region;                      ///< template vertices that scan poorly
};

/// Fits the template to the scan.
/// \throw Error(input) for a scan without triangles, one that looks like millimetres, markers
///        whose names the landmarks lack (all listed), fewer than 3 markers when markers are used;
///        Error(usage) for bad options.
FitResult fit_template(const FitInput& input, const FitOptions& options,
                       const std::function<void(const std::string&)>& on_progress = {});

}  // namespace bodyspace::fit
