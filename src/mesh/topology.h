// Connectivity facts of a triangle mesh: edges, boundary edges and vertices, boundary loops,
// vertex neighbourhoods. Computed from the triangle list alone (no half-edge structure).
#pragma once
#include <cstdint>
#include <utility>
#include <vector>

#include "mesh/mesh.h"

namespace bodyspace::mesh {

/// Each undirected edge once, as (smaller id, larger id), sorted.
std::vector<std::pair<int, int>> unique_edges(const Triangles& triangles);

/// Edges used by exactly one triangle, oriented as in that triangle (a -> b), sorted.
std::vector<std::pair<int, int>> boundary_edges(const Triangles& triangles);

/// Per triangle: bit k set when its edge (corner k -> corner k+1) is used by no other
/// triangle. Linear time (edges bucketed by their lower vertex, no global sort): the scan's
/// BVH needs it for every fit. \pre every index is in [0, vertex_count).
std::vector<std::uint8_t> boundary_edge_mask(const Triangles& triangles, int vertex_count);

/// Per vertex: true when it lies on a boundary edge.
std::vector<bool> boundary_vertices(const Triangles& triangles, int vertex_count);

/// Closed loops of boundary vertices, each in the direction of its boundary edges.
/// Where boundaries touch at a vertex (non-manifold), the walk still ends with every
/// boundary edge in exactly one loop.
std::vector<std::vector<int>> boundary_loops(const Triangles& triangles, int vertex_count);

/// Vertex-to-vertex adjacency in compressed form: neighbours of v are
/// `neighbors[offsets[v] .. offsets[v+1])`, sorted.
struct Adjacency {
  std::vector<int> offsets;
  std::vector<int> neighbors;
};
Adjacency vertex_adjacency(const Triangles& triangles, int vertex_count);

/// Vertex-to-triangle incidence in the same compressed form.
Adjacency vertex_triangles(const Triangles& triangles, int vertex_count);

/// Per vertex: the id of its connected component (vertices joined by triangles), ids 0..count-1
/// in order of each component's first vertex; `count` receives the number of components.
std::vector<int> vertex_components(const Triangles& triangles, int vertex_count, int* count = nullptr);

}  // namespace bodyspace::mesh
