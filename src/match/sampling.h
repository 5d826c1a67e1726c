// Area-weighted vertex samples: the template puts 69 % of its vertices on the head, hands and
// feet, so terms drawn per vertex would weigh those parts over the trunk and limbs.
#pragma once
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "mesh/mesh.h"

namespace bodyspace::match {

/// Per vertex: a third of the area of each triangle around it.
Eigen::VectorXd vertex_areas(const mesh::Points& positions, const mesh::Triangles& triangles);

/// About `count` distinct vertices drawn with probability proportional to `weight`
/// (systematic sampling over the cumulative weight: evenly spread, deterministic in the seed).
std::vector<int> weighted_samples(const Eigen::VectorXd& weight, int count, std::uint64_t seed);

}  // namespace bodyspace::match
