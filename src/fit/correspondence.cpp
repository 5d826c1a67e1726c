#include "fit/correspondence.h"

#include <algorithm>
#include <limits>
#include <string>

#include "common/errors.h"
#include "common/parallel.h"
#include "mesh/geometry.h"

namespace bodyspace::fit {

void ScanTarget::require_fittable(const mesh::Mesh& scan) {
  if (scan.triangle_count() == 0) throw_input("the scan has no triangles (a point cloud cannot be fitted; mesh it first)");
  scan.validate("the scan");
}

void ScanTarget::require_in_metres(const mesh::Mesh& scan) {
  const double scan_height = mesh::bounding_box(scan.positions).extent()(1);
  if (scan_height > 3.0)
    throw_input("the scan is " + std::to_string(scan_height) + " units tall: it looks like millimetres, but bodyspace works in metres");
}

ScanTarget::ScanTarget(const mesh::Mesh& scan)
    : bvh_((require_fittable(scan), scan.positions), scan.triangles),
      face_normals_(mesh::face_normals(scan.positions, scan.triangles)),
      confidence_(scan.confidence) {}

ScanTarget::ScanTarget(const mesh::Mesh& moved, const ScanTarget& same_topology)
    : bvh_(moved.positions, same_topology.bvh()),
      face_normals_(mesh::face_normals(moved.positions, same_topology.triangles())),
      confidence_(moved.confidence) {}

void closest_points(const ScanTarget& scan, const mesh::Points& deformed, int threads, std::vector<spatial::ClosestPoint>& out,
                    double scale) {
  const auto n = static_cast<int>(deformed.rows());
  out.resize(static_cast<size_t>(n));
  const double to_scan = 1 / scale;  // exact at scale 1: the query and its answer are unchanged
  parallel_for(
      n, threads,
      [&](std::int64_t i, int) {
        spatial::ClosestPoint& cp = out[static_cast<size_t>(i)];
        cp = scan.bvh().closest_point(to_scan * deformed.row(i).transpose());
        cp.point *= scale;
        cp.distance *= scale;
      },
      /*min_items_per_worker=*/1000);
}

std::vector<PointTerm> constraints_from(const ScanTarget& scan, const std::vector<spatial::ClosestPoint>& closest,
                                              const mesh::Points& deformed_normals, const Eigen::VectorXd& region_factor,
                                              const CorrespondenceOptions& o, Eigen::VectorXd* weights) {
  const auto n = static_cast<int>(closest.size());
  std::vector<PointTerm> out(static_cast<size_t>(n));
  const bool has_conf = scan.confidence().size() > 0;
  for (int i = 0; i < n; ++i) {
    const spatial::ClosestPoint& cp = closest[static_cast<size_t>(i)];
    PointTerm& c = out[static_cast<size_t>(i)];
    c.vertex[0] = i;
    c.weight = 0;
    if (!cp.found()) continue;
    c.target = cp.point.transpose();
    if (o.closest_only) {
      c.weight = 1;
      continue;
    }
    // Beyond reach, or a hole: fill from the template.
    if (cp.distance > o.max_distance || cp.on_boundary) continue;
    if (!compatible_normals(deformed_normals.row(i), scan.face_normals().row(cp.triangle))) continue;
    double w = 1.0;
    if (has_conf) {
      double conf = 0;
      for (int k = 0; k < 3; ++k) conf += cp.barycentric(k) * scan.confidence()(scan.triangles()(cp.triangle, k));
      w = std::clamp(conf / o.full_confidence, 0.0, 1.0);
    }
    if (region_factor.size()) w *= region_factor(i);
    c.weight = w;
  }
  if (weights) {
    weights->resize(n);
    for (int i = 0; i < n; ++i) (*weights)(i) = out[static_cast<size_t>(i)].weight;
  }
  return out;
}

std::vector<PointTerm> data_constraints(const ScanTarget& scan, const mesh::Points& deformed,
                                              const mesh::Points& deformed_normals, const Eigen::VectorXd& region_factor,
                                              const CorrespondenceOptions& o, Eigen::VectorXd* weights) {
  std::vector<spatial::ClosestPoint> closest;
  closest_points(scan, deformed, o.threads, closest, o.scale);
  return constraints_from(scan, closest, deformed_normals, region_factor, o, weights);
}

}  // namespace bodyspace::fit
