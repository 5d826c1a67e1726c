#include "match/refine.h"

#include <algorithm>

#include "fit/poor_regions.h"

namespace bodyspace::match {

fit::FitOptions refinement_options(fit::FitOptions base, bool scan_markers) {
  std::vector<fit::Stage>& stages = base.schedule.stages;
  if (stages.empty()) return base;
  // The start is the model body fitted to the scan's markers already: warping it through
  // them again only drags it by their placement noise (bench_match's prior: 4.0 -> 3.2 mm).
  if (scan_markers) base.marker_warp = false;
  if (scan_markers) {
    const auto low = [](const fit::Stage& s) { return s.resolution == fit::Resolution::low; };
    const bool all_low = std::all_of(stages.begin(), stages.end(), low);
    if (!all_low) {
      stages.erase(std::remove_if(stages.begin(), stages.end(), low), stages.end());
      return base;
    }
  }
  stages.erase(stages.begin(), stages.end() - 1);
  stages.front().resolution = fit::Resolution::high;
  return base;
}

std::vector<scan::Marker> soft_markers(const mesh::Points& body, const std::vector<body::Landmark>& landmarks) {
  std::vector<scan::Marker> out;
  out.reserve(landmarks.size());
  for (const body::Landmark& l : landmarks)
    if (l.vertex >= 0 && l.vertex < body.rows()) out.push_back({l.name, body.row(l.vertex).transpose()});
  return out;
}

fit::FitSummary refine(fit::Registration& registration, const mesh::Points& start, const mesh::Mesh& scan, const fit::ScanTarget& target,
                       const std::vector<scan::Marker>& markers, const fit::FitControl& control) {
  const bool soft = markers.empty() && registration.options().use_markers;
  const std::vector<scan::Marker> used = soft ? soft_markers(start, registration.registration_template().landmarks) : markers;
  fit::FitRequest request;
  request.scan = &scan;
  request.target = &target;
  request.markers = &used;
  request.start = &start;
  request.poor_region_floor = markers.empty() ? fit::kPoorRegionFloorMarkerless : fit::kPoorRegionFloorWithMarkers;
  return registration.fit(request, control);
}

}  // namespace bodyspace::match
