// Which parts of a body a scan saw: per vertex of the body (in template topology), and for
// the regions a whole-body scanner is known to miss (soles, top of the head, armpits,
// inner thighs).
#pragma once
#include <string>
#include <vector>

#include "body/makehuman.h"
#include "mesh/mesh.h"
#include "spatial/triangle_bvh.h"

namespace bodyspace::scan {

/// Per body vertex: true when the scan surface passes within `tolerance` of it and the
/// nearest scan point is not on a hole's rim.
std::vector<bool> observed_vertices(const mesh::Points& body, const spatial::TriangleBvh& scan, double tolerance);

struct RegionCoverage {
  std::string region;     ///< soles, top_of_head, armpits, inner_thighs
  int vertices = 0;       ///< body vertices in the region
  double unobserved = 0;  ///< fraction of them the scan missed
};

/// The scanner's blind regions on `body`, found from its geometry and the template's
/// landmarks, and how much of each the scan missed.
std::vector<RegionCoverage> region_coverage(const mesh::Points& body, const body::Template& tmpl,
                                            const std::vector<bool>& observed);

}  // namespace bodyspace::scan
