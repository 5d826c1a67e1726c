// The measurements the database keeps for every fit (one column each in fit_measurements,
// migrations 0004 and 0005): the body's surface area and volume, then the whole measurement
// set (anthropometry/definitions.h), taken by the same code as `bodyspace measure` and the
// query language's measure(). What survey queries filter and aggregate without decoding a mesh.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "anthropometry/measurer.h"
#include "body/landmarks.h"
#include "mesh/mesh.h"

namespace bodyspace::anthropometry {

struct MeasurementColumn {
  std::string column;       ///< fit_measurements' column, e.g. "waist_girth_m"
  std::string description;  ///< what it is and how it is taken
};

/// surface_area_m2, volume_m3, then `<name>_m` for each of default_definitions(), in order.
const std::vector<MeasurementColumn>& measurement_columns();

/// The columns' names alone, in the same order (what store::save_measurements takes).
const std::vector<std::string>& measurement_column_names();

/// The index of a column in measurement_columns(). \throw Error(internal) when there is none.
std::size_t measurement_column_index(const std::string& column);

/// Takes the stored measurements of one template's bodies. Bodies of the MakeHuman topology
/// (the joint regressor's) get the whole set; others their area, volume and stature only,
/// the rest NaN (the set's levels need the skeleton's joints).
class StoredMeasurements {
 public:
  StoredMeasurements(const mesh::Triangles& triangles, int vertex_count, const std::vector<body::Landmark>& landmarks);

  /// One value a column, in measurement_columns()' order; NaN where a measurement cannot be
  /// taken on this body. \throw Error(input) for a body of another vertex count.
  std::vector<double> take(const mesh::Points& positions) const;

 private:
  mesh::Triangles triangles_;
  int vertex_count_ = 0;
  std::vector<std::vector<int>> boundary_;  // the holes volume() caps, found once
  std::optional<Measurer> measurer_;
};

}  // namespace bodyspace::anthropometry
