#include "body/measurements.h"

#include "mesh/geometry.h"
#include "mesh/topology.h"

namespace bodyspace::body {

double mosteller_weight_kg(double surface_area_m2, double stature_m) {
  if (stature_m <= 0) return 0;
  return surface_area_m2 * surface_area_m2 * 3600.0 / (stature_m * 100.0);
}

Measurements measure(const mesh::Points& positions, const mesh::Triangles& triangles) {
  return measure(positions, triangles, mesh::boundary_loops(triangles, static_cast<int>(positions.rows())));
}

Measurements measure(const mesh::Points& positions, const mesh::Triangles& triangles, const std::vector<std::vector<int>>& boundary) {
  Measurements m;
  m.stature_m = mesh::bounding_box(positions).extent()(1);
  m.surface_area_m2 = mesh::surface_area(positions, triangles);
  m.volume_m3 = mesh::enclosed_volume(positions, triangles, boundary);
  m.mosteller_weight_kg = mosteller_weight_kg(m.surface_area_m2, m.stature_m);
  return m;
}

}  // namespace bodyspace::body
