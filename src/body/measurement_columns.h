// The measurements the database keeps for every fit (one column each in fit_measurements,
// migration 0004), and taking them all from one body: what survey queries filter and
// aggregate without decoding a mesh.
#pragma once
#include <string>
#include <vector>

#include "body/landmarks.h"
#include "mesh/mesh.h"

namespace bodyspace::body {

struct MeasurementColumn {
  std::string column;       ///< fit_measurements' column, e.g. "waist_girth_m"
  std::string description;  ///< what it is and how it is taken
};

/// stature_m, surface_area_m2, volume_m3, then one `<girth>_girth_m` for each girth of
/// circumference() (girth_definitions(), in its order).
const std::vector<MeasurementColumn>& measurement_columns();

/// One value a column, in measurement_columns()' order; NaN where a measurement cannot be
/// taken on this body (a girth whose slice misses it). `boundary` is the triangles' boundary
/// loops (mesh::boundary_loops, found once for a template).
std::vector<double> take_measurements(const mesh::Points& positions, const mesh::Triangles& triangles,
                                      const std::vector<std::vector<int>>& boundary, const std::vector<Landmark>& landmarks);

}  // namespace bodyspace::body
