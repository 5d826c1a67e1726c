// The flip guard: a template vertex whose triangles turn over during the fit has followed a
// wrong correspondence (a crease the scanner saw as a hole's rim, the far side of a fold, a
// noisy patch finer than the template's triangles). Such vertices lose their data term, with
// rings of neighbours, and their transforms are solved again with the rest held: they are
// then filled from the template, as the paper fills holes. Flipped is measured against the
// source the transforms act on (the template, marker-warped).
#pragma once
#include <utility>
#include <vector>

#include "fit/energy.h"
#include "mesh/mesh.h"
#include "mesh/topology.h"

namespace bodyspace::fit {

/// Triangles whose deformed normal points against their source normal.
std::vector<int> flipped_triangles(const mesh::Points& deformed, const mesh::Triangles& triangles,
                                   const mesh::Points& source_normals);

/// Sets `masked` for the vertices of `triangles` and `rings` rings of their neighbours (the
/// rings pass through vertices masked before); returns how many vertices were newly masked.
int mask_around(const mesh::Triangles& mesh_triangles, const mesh::Adjacency& adjacency, const std::vector<int>& triangles,
                int rings, std::vector<char>& masked);

/// Adds `rings` rings of neighbours to the vertices set in `mask`.
void grow_mask(const mesh::Adjacency& adjacency, int rings, std::vector<char>& mask);

/// Minimises alpha*Ed + beta*Es + gamma*Em over the transforms of the vertices in `subset`
/// alone, every other transform held as it is in X: one small sparse solve, the exact
/// minimiser of the energy over those unknowns (a block of block coordinate descent).
void solve_subset(const mesh::Points& source, const std::vector<std::pair<int, int>>& edges,
                  const std::vector<PointTerm>& data, double alpha, const std::vector<PointTerm>& markers,
                  double beta, double gamma, const std::vector<char>& subset, Transforms& X);

}  // namespace bodyspace::fit
