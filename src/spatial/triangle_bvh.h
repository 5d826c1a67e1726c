// Ray casting and closest-point queries on a triangle mesh, over an Embree BVH that is
// built once and reused for any number of queries (from any number of threads).
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "mesh/mesh.h"

namespace bodyspace::spatial {

struct RayHit {
  bool hit = false;
  int triangle = -1;
  double t = 0;  ///< distance along the (unit) direction
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();  ///< weights of the triangle's corners
};

struct ClosestPoint {
  int triangle = -1;  ///< -1 when nothing lies within the search radius
  double distance = std::numeric_limits<double>::infinity();
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();
  bool on_boundary = false;  ///< the point lies on a boundary edge (or boundary vertex)
  bool found() const { return triangle >= 0; }
};

class TriangleBvh {
 public:
  /// Builds the BVH. The mesh is copied; later changes to the arrays do not affect it.
  /// \throw Error(internal) when Embree fails to start.
  TriangleBvh(const mesh::Points& positions, const mesh::Triangles& triangles);
  /// A BVH over `positions` with `same_topology`'s triangles and boundary edges (a smoothed
  /// copy of a scan, say): the connectivity work is not repeated.
  /// \pre positions has as many rows as same_topology's positions.
  TriangleBvh(const mesh::Points& positions, const TriangleBvh& same_topology);
  ~TriangleBvh();
  TriangleBvh(TriangleBvh&&) noexcept;
  TriangleBvh& operator=(TriangleBvh&&) noexcept;

  /// First hit of the ray origin + t * direction for t in [t_min, t_max]; `direction`
  /// need not be unit length (t is then measured in its units).
  RayHit intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_min = 0,
                   double t_max = std::numeric_limits<double>::infinity()) const;

  /// Whether anything blocks the segment (faster than intersect).
  bool occluded(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_min, double t_max) const;

  /// The closest point of the surface to `p` within `max_distance`, with its triangle,
  /// barycentric coordinates, and whether it lies on a boundary edge.
  ClosestPoint closest_point(const Eigen::Vector3d& p,
                             double max_distance = std::numeric_limits<double>::infinity()) const;

  const mesh::Points& positions() const;
  const mesh::Triangles& triangles() const;
  /// Per triangle: bit k set when its edge (k, k+1) is a boundary edge (see mesh/topology.h).
  const std::vector<std::uint8_t>& boundary_mask() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bodyspace::spatial
