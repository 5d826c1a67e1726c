#include "anthropometry/stored_measurements.h"

#include <limits>

#include "common/errors.h"
#include "mesh/geometry.h"
#include "mesh/topology.h"

namespace bodyspace::anthropometry {

const std::vector<MeasurementColumn>& measurement_columns() {
  static const std::vector<MeasurementColumn> columns = [] {
    std::vector<MeasurementColumn> c = {
        {"surface_area_m2", "the skin's area (square metres)"},
        {"volume_m3", "the enclosed volume, eyes and mouth capped (cubic metres)"},
    };
    for (const MeasurementDefinition& d : default_definitions())
      c.push_back({d.name + "_m", d.description + " (" + d.standard + ", metres)"});
    return c;
  }();
  return columns;
}

const std::vector<std::string>& measurement_column_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const MeasurementColumn& c : measurement_columns()) n.push_back(c.column);
    return n;
  }();
  return names;
}

std::size_t measurement_column_index(const std::string& column) {
  const auto& c = measurement_columns();
  for (std::size_t i = 0; i < c.size(); ++i)
    if (c[i].column == column) return i;
  throw_internal("no stored measurement column '" + column + "'");
}

StoredMeasurements::StoredMeasurements(const mesh::Triangles& triangles, int vertex_count, const std::vector<body::Landmark>& landmarks)
    : triangles_(triangles), vertex_count_(vertex_count), boundary_(mesh::boundary_loops(triangles, vertex_count)) {
  if (vertex_count == transfer::default_joint_regressor().vertex_count) measurer_.emplace(makehuman_measurer(triangles, landmarks));
}

std::vector<double> StoredMeasurements::take(const mesh::Points& positions) const {
  if (positions.rows() != vertex_count_)
    throw_input("a body of " + std::to_string(positions.rows()) + " vertices for a template of " + std::to_string(vertex_count_));
  std::vector<double> out = {mesh::surface_area(positions, triangles_), mesh::enclosed_volume(positions, triangles_, boundary_)};
  if (measurer_) {
    const std::vector<double> set = measurer_->measure_all(positions);
    out.insert(out.end(), set.begin(), set.end());
    return out;
  }
  for (const MeasurementDefinition& d : default_definitions())
    out.push_back(d.name == "stature" ? positions.col(1).maxCoeff() - positions.col(1).minCoeff() : std::numeric_limits<double>::quiet_NaN());
  return out;
}

}  // namespace bodyspace::anthropometry
