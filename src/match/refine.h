// The non-rigid registration from a fitted model body (Allen et al. 2003, 4.4): the body,
// posed and shaped by the articulated fit, becomes the registration's template. Markers keep
// the skin from sliding along the surface: the scan's own when it has them, otherwise the
// model body's landmark vertices where the model put them (soft markers), since the
// registration's data term alone says nothing about tangential position.
#pragma once
#include <functional>
#include <vector>

#include "body/landmarks.h"
#include "fit/fit_summary.h"
#include "mesh/mesh.h"
#include "scan/markers.h"

namespace bodyspace::match {

struct RefineInput {
  const mesh::Points* start = nullptr;                 ///< the model body, template topology, on the scan
  const mesh::Triangles* triangles = nullptr;
  const std::vector<body::Landmark>* landmarks = nullptr;  ///< the template's (or the user's) landmarks
  std::vector<int> poor_region;  ///< faded as in the registration, with the scan's markers only (see refine.cpp)
  const mesh::Mesh* scan = nullptr;
  /// The scan's markers (names of `landmarks`); empty: the start body's landmark vertices are used.
  std::vector<scan::Marker> markers;
  bool use_soft_markers = true;  ///< false: without markers, the registration's data and smoothness alone
  int threads = 0;
  std::function<bool()> cancelled;
};

/// The start body's landmark vertices as markers.
std::vector<scan::Marker> soft_markers(const mesh::Points& body, const std::vector<body::Landmark>& landmarks);

/// \throw Error(usage) "the fit was cancelled"; as fit::Registration otherwise.
fit::FitSummary refine(const RefineInput& in);

}  // namespace bodyspace::match
