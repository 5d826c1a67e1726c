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

/// The one compatibility rule of every fit: a body point and a scan point may correspond only
/// when their unit normals are less than an angle apart, and the angle is one of two, set by
/// how far the fit may still be from the scan (measured on bench_match, seed 4242's 16 scans):
/// - the registration (the body is on the scan, from markers or a search): 90 degrees, Allen
///   et al.'s. At 60 its markerless refinements left more vertices off the scan (posed 7:
///   1.71 mm off, against 1.17 at 90); its template fits moved by 0.04 mm (bench_fit).
/// - the articulated body's search and its scores (the body may be 30 cm and a quarter turn
///   off): 60 degrees. At 90 an arm of posed 7 found the trunk (32.7 mm), and the posed median
///   went from 4.1 to 5.1 mm.
constexpr double kRegistrationNormalsCos = 0.0, kSearchNormalsCos = 0.5;
template <typename A, typename B>
bool compatible_normals(const A& body_normal, const B& scan_normal, double min_cos = kRegistrationNormalsCos) {
  return body_normal.dot(scan_normal) > min_cos;
}

struct CorrespondenceOptions {
  double max_distance = 100;   ///< working units (mm): farther points are no correspondence (10 cm)
  double full_confidence = 0.2;  ///< confidence at and above which a point has full weight
  int threads = 0;
  /// The deformed positions' units per the scan's: the registration works in millimetres on a
  /// scan (and its ScanTarget) in metres.
  double scale = 1;
  /// Every vertex gets its closest point with weight 1, whatever the distance, normals or
  /// rims: for an optimiser that freezes the weights and needs a continuous energy.
  bool closest_only = false;
};

/// A scan prepared for closest-point queries: BVH, face normals, per-vertex confidence. Built
/// once per scan, in the scan's units (metres), and handed to every fit of it: the articulated
/// body's search and the registration after it share one.
class ScanTarget {
 public:
  /// Confidence may be empty (then everything counts fully).
  /// \throw Error(input) as require_fittable.
  explicit ScanTarget(const mesh::Mesh& scan);
  /// The one check of every fit's scan: it has triangles, and they are valid.
  /// \throw Error(input) "the scan has no triangles (a point cloud cannot be fitted; ...)".
  static void require_fittable(const mesh::Mesh& scan);
  /// A scan over 3 units tall is in millimetres, not metres.
  /// \throw Error(input) "the scan is H units tall: it looks like millimetres, ...".
  static void require_in_metres(const mesh::Mesh& scan);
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
/// kinds of constraints below are made from. `deformed` is in `scale` times the scan's units,
/// and so are the points and distances found. `out` is resized.
void closest_points(const ScanTarget& scan, const mesh::Points& deformed, int threads, std::vector<spatial::ClosestPoint>& out,
                    double scale = 1);

/// The constraints of closest points found by closest_points (see data_constraints): one
/// closest-point pass then serves a frozen-weight step and the weight renewal after it.
std::vector<PointTerm> constraints_from(const ScanTarget& scan, const std::vector<spatial::ClosestPoint>& closest,
                                              const mesh::Points& deformed_normals, const Eigen::VectorXd& region_factor,
                                              const CorrespondenceOptions& options, Eigen::VectorXd* weights = nullptr);

/// One constraint per vertex of `deformed` (vertex ids as in `deformed`), targets on the
/// scan; `weights` receives each vertex's data weight (0 = filled from the template).
/// `region_factor` (empty = all ones) multiplies the weights.
std::vector<PointTerm> data_constraints(const ScanTarget& scan, const mesh::Points& deformed,
                                              const mesh::Points& deformed_normals, const Eigen::VectorXd& region_factor,
                                              const CorrespondenceOptions& options, Eigen::VectorXd* weights = nullptr);

}  // namespace bodyspace::fit
