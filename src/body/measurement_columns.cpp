#include "body/measurement_columns.h"

#include <cmath>
#include <limits>

#include "body/circumference.h"
#include "body/measurements.h"
#include "common/errors.h"

namespace bodyspace::body {

const std::vector<MeasurementColumn>& measurement_columns() {
  static const std::vector<MeasurementColumn> columns = [] {
    std::vector<MeasurementColumn> c = {
        {"stature_m", "the body's height: its bounding box, floor to crown (metres)"},
        {"surface_area_m2", "the skin's area (square metres)"},
        {"volume_m3", "the enclosed volume, eyes and mouth capped (cubic metres)"},
    };
    for (const GirthDefinition& g : girth_definitions())
      c.push_back({g.name + "_girth_m", g.name + " girth, " + g.description + ": a tape's length around the slice (metres)"});
    return c;
  }();
  return columns;
}

std::vector<double> take_measurements(const mesh::Points& positions, const mesh::Triangles& triangles,
                                      const std::vector<std::vector<int>>& boundary, const std::vector<Landmark>& landmarks) {
  const Measurements m = measure(positions, triangles, boundary);
  std::vector<double> out = {m.stature_m, m.surface_area_m2, m.volume_m3};
  for (const GirthDefinition& g : girth_definitions()) {
    double value = std::numeric_limits<double>::quiet_NaN();
    try {
      value = circumference(positions, triangles, landmarks, g.name);
    } catch (const Error& e) {
      // A slice that misses this body leaves the girth unknown; a template without the
      // landmarks is not a body to store.
      if (e.kind() != ErrorKind::data) throw;
    }
    out.push_back(value);
  }
  return out;
}

}  // namespace bodyspace::body
