// The data term's correspondences: for each deformed template vertex, the closest
// compatible point of the scan (on its triangles), and the weight that point earns
// (Allen et al. 2003, 3.2 and 3.4: zero on a hole's rim, the scan's confidence, regions
// of the template that scan poorly faded out).
#pragma once
#include <vector>

#include <Eigen/Core>

#include "fit/energy.h"
#include "mesh/mesh.h"
#include "spatial/triangle_bvh.h"

namespace bodyspace::fit {

struct CorrespondenceOptions {
  double max_distance = 100;   ///< working units (mm): farther points are no correspondence (10 cm)
  double full_confidence = 0.2;  ///< confidence at and above which a point has full weight
  int threads = 0;
  /// Every vertex gets its closest point with weight 1, whatever the distance, normals or
  /// rims: for an optimiser that freezes the weights and needs a continuous energy.
  bool closest_only = false;
};

/// A scan prepared for closest-point queries: BVH, face normals, per-vertex confidence.
class ScanTarget {
 public:
  /// \pre scan has triangles; confidence may be empty (then everything counts fully).
  explicit ScanTarget(const mesh::Mesh& scan);
  /// The same scan's triangles over other positions (the smoothed scan of the low
  /// resolution): its boundary edges are taken from `same_topology`, not found again.
  ScanTarget(const mesh::Mesh& moved, const ScanTarget& same_topology);
  const spatial::TriangleBvh& bvh() const { return bvh_; }
  const mesh::Points& face_normals() const { return face_normals_; }
  const Eigen::VectorXf& confidence() const { return confidence_; }
  const mesh::Triangles& triangles() const { return bvh_.triangles(); }

 private:
  spatial::TriangleBvh bvh_;
  mesh::Points face_normals_;
  Eigen::VectorXf confidence_;
};

/// The closest point of the scan to every vertex of `deformed`, with no radius: what both
/// kinds of constraints below are made from. `out` is resized.
void closest_points(const ScanTarget& scan, const mesh::Points& deformed, int threads, std::vector<spatial::ClosestPoint>& out);

/// The constraints of closest points found by closest_points (see data_constraints): one
/// closest-point pass then serves a frozen-weight step and the weight renewal after it.
std::vector<PointConstraint> constraints_from(const ScanTarget& scan, const std::vector<spatial::ClosestPoint>& closest,
                                              const mesh::Points& deformed_normals, const Eigen::VectorXd& region_factor,
                                              const CorrespondenceOptions& options, Eigen::VectorXd* weights = nullptr);

/// One constraint per vertex of `deformed` (vertex ids as in `deformed`), targets on the
/// scan; `weights` receives each vertex's data weight (0 = filled from the template).
/// `region_factor` (empty = all ones) multiplies the weights.
std::vector<PointConstraint> data_constraints(const ScanTarget& scan, const mesh::Points& deformed,
                                              const mesh::Points& deformed_normals, const Eigen::VectorXd& region_factor,
                                              const CorrespondenceOptions& options, Eigen::VectorXd* weights = nullptr);

}  // namespace bodyspace::fit
