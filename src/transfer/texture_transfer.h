// Texture transfer (Allen et al. 2003, section 4.1's shared parameterisation): the colour of
// a scan carried onto its fitted body, vertex by vertex (from the closest point of the scan,
// interpolated in its triangle), and baked into an image in the template's UV space. Every
// body in template topology shares the UVs, so the colours and the image move to any other
// body as they are.
#pragma once
#include <vector>

#include "common/image.h"
#include "mesh/mesh.h"

namespace bodyspace::transfer {

struct VertexColors {
  mesh::Colors colors;      ///< one a vertex
  std::vector<char> seen;   ///< the colour came from the scan (else: from seen neighbours)
  std::size_t seen_count() const;
};

/// The scan's colour at each fitted vertex's closest point within `max_distance_m` (and not
/// on a hole's rim); the others take their seen neighbours' colours, spread over the
/// template's edges. \throw Error(input) when the scan has no colours or no triangles.
VertexColors transfer_scan_colors(const mesh::Points& fitted, const mesh::Triangles& triangles, const mesh::Mesh& scan,
                                  double max_distance_m = 0.01);

/// The colours as an image in UV space (`size` x `size`), each triangle filled by
/// interpolation and the islands grown by a few pixels so that filtering shows no seams.
/// \throw Error(usage) when the counts disagree or the size is outside 16..8192.
Image bake_texture(const mesh::Colors& colors, const mesh::Triangles& triangles, const mesh::Uvs& texcoords,
                   const mesh::Triangles& corner_texcoords, int size);

/// The share of seen vertices whose colour is nearer the checkerboard's colour at the
/// vertex's own UV than the other square's (the virtual scanner's default texture).
/// `skip` lists vertices to leave out (UV seams, where a vertex has two squares).
double checker_score(const VertexColors& c, const mesh::Uvs& vertex_uvs, int squares, const std::vector<int>& skip);

}  // namespace bodyspace::transfer
