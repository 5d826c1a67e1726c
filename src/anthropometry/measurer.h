// Taking the measurement set (anthropometry/definitions.h) on bodies of one template. Built
// once per template (its triangles, landmarks and joint regressor), then used for every
// body, from any thread. Levels are found from each body's own shape (the narrowest girth
// between the ribs and the iliac crests, the buttocks' greatest protrusion, the split of
// the legs), so a fit whose skin slid along the surface is measured where the body is.
#pragma once
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "anthropometry/definitions.h"
#include "anthropometry/point_language.h"
#include "body/landmarks.h"
#include "mesh/mesh.h"
#include "transfer/joint_regressor.h"

namespace bodyspace::anthropometry {

using Polyline = std::vector<Eigen::Vector3d>;

/// A measurement and where it was taken: its tape's or caliper's path on the body (for
/// pictures and checks), and for girths the plane's level point.
struct Traced {
  double value = std::numeric_limits<double>::quiet_NaN();
  std::vector<Polyline> paths;
};

class Measurer {
 public:
  /// \throw Error(data) when the regressor is for bodies of another vertex count.
  Measurer(mesh::Triangles triangles, std::vector<body::Landmark> landmarks, const transfer::JointRegressor& joints,
           std::vector<MeasurementDefinition> definitions = default_definitions());

  const std::vector<MeasurementDefinition>& definitions() const { return definitions_; }
  int vertex_count() const { return joints_.vertex_count; }

  /// Every measurement in definitions()' order, metres; NaN where one cannot be taken on this
  /// body (a cut that misses it, a landmark the template lacks).
  /// \throw Error(input) for a body of another vertex count.
  std::vector<double> measure_all(const mesh::Points& positions) const;
  /// One measurement by name or alias. \throw Error(usage) for an unknown name, Error(input)
  /// for a body of another vertex count, Error(data) naming the measurement and what it
  /// lacks (a landmark, a cut that misses the body).
  double measure(const mesh::Points& positions, std::string_view name) const;
  /// The same, with its path on the body.
  Traced trace(const mesh::Points& positions, std::string_view name) const;
  /// Several by name, sharing the body's cuts (what measure_all shares), in the order asked.
  /// \throw as measure().
  std::vector<double> measure_some(const mesh::Points& positions, const std::vector<std::string>& names) const;

  // For the per-body work (measurer.cpp).
  const mesh::Triangles& triangles() const { return triangles_; }
  const std::vector<body::Landmark>& landmarks() const { return landmarks_; }
  const transfer::JointRegressor& joints() const { return joints_; }

 private:
  mesh::Triangles triangles_;
  std::vector<body::Landmark> landmarks_;
  transfer::JointRegressor joints_;
  std::vector<MeasurementDefinition> definitions_;
  PointCatalog points_;  // every expression of definitions_, parsed once
};

/// The measurer of the MakeHuman template: its triangles and landmarks, the project's joint
/// regressor and measurement set. Bodies of other topologies are refused by measure().
Measurer makehuman_measurer(const mesh::Triangles& triangles, const std::vector<body::Landmark>& landmarks);

}  // namespace bodyspace::anthropometry
