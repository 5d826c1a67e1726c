// Scoring a body in template topology against its ground truth: per-vertex correspondence
// error (all vertices, those the scan saw, those in its holes) and distance to the scan.
#pragma once
#include <vector>

#include "mesh/mesh.h"
#include "spatial/triangle_bvh.h"

namespace bodyspace::scan {

struct ErrorStats {
  int count = 0;
  double mean_mm = 0, median_mm = 0, p95_mm = 0, max_mm = 0;
};

/// Statistics of distances given in metres (reported in millimetres).
ErrorStats error_stats(std::vector<double> distances_m);

struct FitScore {
  ErrorStats all;          ///< |fitted_i - truth_i| over every vertex
  ErrorStats seen;         ///< over vertices the scan observed
  ErrorStats holes;        ///< over vertices in the scan's holes
  ErrorStats to_scan;      ///< fitted vertices' distance to the scan surface (seen vertices)
};

/// \pre fitted, truth and observed have one entry per template vertex.
FitScore score_fit(const mesh::Points& fitted, const mesh::Points& truth, const std::vector<bool>& observed,
                   const spatial::TriangleBvh& scan);

}  // namespace bodyspace::scan
