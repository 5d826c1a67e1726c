// Repairs a fused scan surface the way scanner software does: drop the triangles on edges
// that more than two triangles share, close pinholes the fusion left in seen regions, and
// drop small floating pieces. Real holes (more than a few millimetres across) stay open.
#pragma once
#include "mesh/mesh.h"

namespace bodyspace::scan {

struct CleanupStats {
  int non_manifold_triangles = 0;  ///< removed for sitting on an edge of 3+ triangles
  int filled_holes = 0;            ///< pinholes closed
  int removed_components = 0;      ///< small floating pieces removed
};

struct CleanupOptions {
  double max_filled_perimeter_m = 0.03;  ///< holes with a shorter rim are closed
  int max_filled_edges = 16;
  int min_component_triangles = 200;
};

/// Cleans `m` (positions and triangles only; other properties are dropped).
CleanupStats clean_scan_mesh(mesh::Mesh& m, const CleanupOptions& options);

}  // namespace bodyspace::scan
