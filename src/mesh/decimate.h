// Decimation to a target vertex count (quadric error, no normal flips), with the map from
// each fine vertex onto the coarse surface that the two-resolution registration needs.
#pragma once
#include <vector>

#include "mesh/mesh.h"

namespace bodyspace::mesh {

/// Where a fine vertex lies on the coarse surface: a triangle and barycentric weights.
struct SurfacePoint {
  int triangle = -1;
  Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();
};

struct DecimationResult {
  Points positions;                     ///< coarse vertex positions (a subset of the fine ones)
  Triangles triangles;                  ///< coarse triangles
  std::vector<int> coarse_to_fine;      ///< coarse vertex -> the fine vertex it was
  std::vector<SurfacePoint> fine_to_coarse;  ///< fine vertex -> closest point on the coarse surface

  /// Fine positions carried onto the coarse surface's deformation: each fine vertex
  /// takes the barycentric blend of its coarse triangle's corners in `coarse`.
  Points upsample(const Points& coarse) const;
};

/// Decimates to at most `target_vertices` vertices (fewer only when the mesh cannot be
/// collapsed further without flipping normals). Vertex positions are kept (no
/// optimal-point placement), so every coarse vertex is a fine vertex.
/// \throw Error(usage) when target_vertices < 4 or the mesh has no triangles.
DecimationResult decimate(const Points& positions, const Triangles& triangles, int target_vertices);

}  // namespace bodyspace::mesh
