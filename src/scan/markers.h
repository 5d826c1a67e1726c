// Markers as a scanner's operator places them: the template's landmarks on the body,
// moved along the skin by placement noise and snapped onto the scan; `name,x,y,z` files.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "body/landmarks.h"
#include "mesh/mesh.h"
#include "spatial/triangle_bvh.h"

namespace bodyspace::scan {

struct Marker {
  std::string name;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

struct MarkerOptions {
  double placement_noise_m = 0.005;  ///< sigma of the tangential displacement
  int drop = 0;                      ///< this many markers (chosen at random) are left out
  std::uint64_t seed = 1;
};

/// Places the landmarks of `body` (template topology, with its vertex normals) and snaps
/// each onto `scan`. Markers keep the landmark order, less the dropped ones.
/// \throw Error(usage) when more markers are to be dropped than there are.
std::vector<Marker> place_markers(const mesh::Points& body, const mesh::Points& normals,
                                  const std::vector<body::Landmark>& landmarks, const spatial::TriangleBvh& scan,
                                  const MarkerOptions& options);

/// `name,x,y,z` with a header line.
std::string markers_to_csv(const std::vector<Marker>& markers);

/// Parses a markers CSV. \throw Error(input) naming the source and line.
std::vector<Marker> parse_markers(std::string_view csv, std::string_view source);

}  // namespace bodyspace::scan
