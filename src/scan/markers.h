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

/// How far from its landmark an operator puts a marker on the skin (a standard deviation):
/// about 5 mm, the scanning protocols' figure. The virtual scanner's placement noise, and the
/// marker noise every fit assumes unless told otherwise.
constexpr double kMarkerSigmaMetres = 0.005;

/// A marker whose name was found among the landmarks: the template vertex it sits on.
struct ResolvedMarker {
  int vertex = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

/// The one place markers are named by landmarks (the registration, the articulated body's
/// fits, every command): each marker's vertex, in the markers' order.
/// \throw Error(input) "markers <whose> does not know: A, B" listing every unknown name, where
///        `whose` names the landmark set (e.g. "the template 'makehuman'").
std::vector<ResolvedMarker> resolve_markers(const std::vector<body::Landmark>& landmarks, const std::vector<Marker>& markers,
                                            const std::string& whose);

struct MarkerOptions {
  double placement_noise_m = kMarkerSigmaMetres;  ///< sigma of the tangential displacement
  int drop = 0;                      ///< this many markers (chosen at random) are left out
  std::uint64_t seed = 1;
};

/// Places the landmarks of `body` (template topology, with its vertex normals) and snaps
/// each onto `scan`. Markers keep the landmark order, less the dropped ones.
/// \throw Error(usage) when more markers are to be dropped than there are.
std::vector<Marker> place_markers(const mesh::Points& body, const mesh::Points& normals,
                                  const std::vector<body::Landmark>& landmarks, const spatial::TriangleBvh& scan,
                                  const MarkerOptions& options);

/// Markers that lie where the scan is: every marker within 1.5 times the scan's half-diagonal
/// of its bounding box's centre. Markers in other units than the scan (millimetres beside a
/// scan in metres), or of another scan, place the person where the scan is not, and a fit
/// then stores a wreck. \throw Error(input) saying how many lie far outside, and their
/// coordinates' non-finite values.
void require_markers_on_scan(const mesh::Points& scan_positions, const std::vector<Marker>& markers);

/// `name,x,y,z` with a header line.
std::string markers_to_csv(const std::vector<Marker>& markers);

/// Parses a markers CSV. \throw Error(input) naming the source and line, or the source when it
/// holds no marker.
std::vector<Marker> parse_markers(std::string_view csv, std::string_view source);

}  // namespace bodyspace::scan
