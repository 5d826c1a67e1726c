// Measurements of a body in template topology: stature, surface area, volume, and
// MakeHuman's weight estimate from surface area (Mosteller's formula).
#pragma once
#include <vector>

#include "mesh/mesh.h"

namespace bodyspace::body {

struct Measurements {
  double stature_m = 0;         ///< bounding-box height (MakeHuman's "height")
  double surface_area_m2 = 0;
  double volume_m3 = 0;         ///< holes (eyes, mouth) capped
  double mosteller_weight_kg = 0;  ///< BSA^2 * 3600 / height_cm
};

/// Measures a body given its positions and the template's triangles.
Measurements measure(const mesh::Points& positions, const mesh::Triangles& triangles);
/// The same with the triangles' boundary loops known (mesh::boundary_loops): finding them sorts
/// every half-edge, half the cost of a measure, and many bodies of one template share them.
Measurements measure(const mesh::Points& positions, const mesh::Triangles& triangles, const std::vector<std::vector<int>>& boundary);

/// Mosteller: body surface area (m^2) = sqrt(height_cm * weight_kg / 3600), solved for weight.
double mosteller_weight_kg(double surface_area_m2, double stature_m);

}  // namespace bodyspace::body
