#include "match/refine.h"

#include "common/errors.h"
#include "fit/registration.h"

namespace bodyspace::match {

std::vector<scan::Marker> soft_markers(const mesh::Points& body, const std::vector<body::Landmark>& landmarks) {
  std::vector<scan::Marker> out;
  out.reserve(landmarks.size());
  for (const body::Landmark& l : landmarks)
    if (l.vertex >= 0 && l.vertex < body.rows()) out.push_back({l.name, body.row(l.vertex).transpose()});
  return out;
}

fit::FitSummary refine(const RefineInput& in) {
  if (!in.start || !in.triangles || !in.landmarks || !in.scan) throw_internal("match::refine: missing input");
  const std::vector<scan::Marker> markers = in.markers.empty() ? soft_markers(*in.start, *in.landmarks) : in.markers;
  fit::FitInput fi;
  fi.template_positions = in.start;
  fi.template_triangles = in.triangles;
  fi.landmarks = in.landmarks;
  fi.scan = in.scan;
  fi.markers = &markers;
  // Poor regions (fingers, toes, ears) lean on the markers and the template where the scan is
  // unreliable. Without the scan's markers there is nothing to lean on but the model's guess,
  // and the scan is the only witness of where a hand is: their data weight stays (measured on
  // bench_match: the hands stayed 3-4 mm off the scan, and 3 of 32 fits failed on them).
  if (!in.markers.empty()) fi.poor_region = in.poor_region;
  fit::FitOptions fo;
  fo.threads = in.threads;
  fo.use_markers = !in.markers.empty() || in.use_soft_markers;
  fit::FitControl control;
  control.cancelled = in.cancelled;
  fit::FitSummary r = fit::fit_template(fi, fo, control);
  if (r.termination == fit::Termination::cancelled) throw_usage("the fit was cancelled");
  return r;
}

}  // namespace bodyspace::match
