// The smooth surface a triangle mesh stands for: curved PN triangles (Vlachos et al.,
// "Curved PN Triangles", I3D 2001), a cubic patch per triangle built from its corners and
// their vertex normals. The patches pass through every vertex and meet along each edge
// (an edge's curve depends only on its two ends), so the surface is closed where the mesh
// is, and a convex part's facets no longer lie inside it: the skin a body mesh samples.
//
// The virtual scanner scans this surface rather than the facets, as a real scanner sees a
// person's skin: a fit whose vertices slide along a faceted truth lands on its facets,
// inside its vertices, and a girth through them shrinks by a share of the facets' sag
// (a 3 mm slide takes 2-3 mm off a thigh's girth) that no real scan shows.
#pragma once
#include <vector>

#include "mesh/mesh.h"

namespace bodyspace::mesh {

struct SmoothTessellation {
  Points positions;
  Triangles triangles;
  std::vector<int> parent;  ///< per triangle: the input triangle it lies on
};

/// Each triangle's patch tessellated into segments x segments triangles (segments >= 1; 1
/// gives the flat mesh back). Normals are the area-weighted vertex normals of `positions`.
/// Vertices along shared edges are repeated, not merged (the surface is for casting rays and
/// finding closest points, which need no connectivity).
/// \throw Error(usage) for segments < 1.
SmoothTessellation smooth_tessellation(const Points& positions, const Triangles& triangles, int segments);

}  // namespace bodyspace::mesh
