// Smoothness edges across folds. The paper's smoothness runs over the template's edges, so
// two layers of a fold that lie millimetres apart in space (the lips' inner faces, an ear's
// rim and the skin behind it, an eyelid over the eyeball, neighbouring fingers) are far
// apart along the mesh, and their transforms are free to differ. Where data holds such a
// region (poor regions carry none), each layer follows its own border and they cross:
// flipped triangles. Tying vertices that are close in space makes a fold move as one.
#pragma once
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "mesh/mesh.h"

namespace bodyspace::fit {

/// Pairs {i, j} (i < j) of vertices no more than `radius` apart in space, both with
/// `region_factor` below 1 (inside a poor region), that are not in `existing` (the mesh's
/// own edges, sorted pairs with first < second). Empty when radius <= 0.
std::vector<std::pair<int, int>> fold_edges(const mesh::Points& positions, const Eigen::VectorXd& region_factor,
                                            double radius, const std::vector<std::pair<int, int>>& existing);

}  // namespace bodyspace::fit
