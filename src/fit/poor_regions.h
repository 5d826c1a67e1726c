// Template regions that scan poorly (fingers, ears): their data weight is multiplied by a
// factor that is 0 deep inside and rises to 1 at the region's border, so the template's
// own detail is carried into place (Allen et al. 2003, 3.4).
#pragma once
#include <filesystem>
#include <vector>

#include <Eigen/Core>

#include "body/makehuman.h"
#include "mesh/mesh.h"

namespace bodyspace::fit {

/// The MakeHuman template's fingers and toes (vertices weighted mostly to their bones), ears (near
/// the tragion landmarks, lateral of them), eyes and lips (within 2.2 cm of the eyeballs'
/// centres and 2.8 cm of the mouth) and the hidden insides of the face (mouth, nostrils,
/// eyelids: head vertices whose normal ray runs back into the head within 8 cm).
std::vector<int> default_poor_regions(body::MakeHuman& model);

/// Reads a region file: vertex ids, one per line or separated by commas/spaces; `#` comments.
/// \throw Error(input) naming the file and line for a token that is no id in [0, vertex_count).
std::vector<int> read_region_file(const std::filesystem::path& path, int vertex_count);

/// Per template vertex: 1 outside the regions; inside, the distance along edges to the
/// region's border divided by `taper`, subtracted from 1 and clamped to [0, 1].
Eigen::VectorXd region_factors(const mesh::Points& positions, const mesh::Triangles& triangles,
                               const std::vector<int>& region, double taper);

/// The one poor-region weighting of every fit: a vertex's data weight is its region factor
/// (above) lifted to `floor`, floor + (1 - floor) * factor. The floor says how much a poor
/// region's data still counts, and depends only on what else holds the region's shape:
/// - kPoorRegionFloorWithMarkers: the scan's markers and the template hold it (the
///   registration, Allen et al. 2003, 3.4): the template's detail is carried into place;
/// - kPoorRegionFloorSearch: the articulated body's search, whose shape space holds it, but a
///   hand's turn is told by its fingers' data;
/// - kPoorRegionFloorMarkerless: the refinement of a markerless fit, where the model's guess
///   is all that holds the region and the scan is the only witness of where a hand is
///   (measured on bench_match when faded: the hands stayed 3-4 mm off the scan, and 3 of 32
///   fits failed on them).
constexpr double kPoorRegionFloorWithMarkers = 0, kPoorRegionFloorSearch = 0.3, kPoorRegionFloorMarkerless = 1;
Eigen::VectorXd poor_region_weights(const Eigen::VectorXd& factors, double floor);

}  // namespace bodyspace::fit
