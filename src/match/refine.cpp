#include "match/refine.h"

#include <algorithm>

#include "fit/poor_regions.h"

namespace bodyspace::match {

fit::FitOptions refinement_options(fit::FitOptions base) {
  std::vector<fit::Stage>& stages = base.schedule.stages;
  stages.erase(std::remove_if(stages.begin(), stages.end(), [](const fit::Stage& s) { return s.resolution == fit::Resolution::low; }),
               stages.end());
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
