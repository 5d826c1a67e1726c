// Cutting a body by planes, as a tape measure or a caliper sees it: the loops where a plane
// meets the surface, the loop around a body part, and a tape's length around a loop (the
// convex hull's perimeter: a tape spans the hollows) or a contour's (it follows them).
//
// Many cuts of one body share a direction (every horizontal girth; the search for a waist
// cuts the trunk forty times), so the triangles are binned once per direction by their span
// along it, and a cut reads only the bin its level falls in. A slicer is one body's, used
// from one thread (its bins are made on demand).
#pragma once
#include <limits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "mesh/mesh.h"

namespace bodyspace::anthropometry {

using Point2 = Eigen::Vector2d;
using Loop = std::vector<Point2>;

/// A family of parallel planes: points p with p.normal = level. In-plane coordinates are
/// (p.u, p.v); u, v and normal are orthonormal.
struct PlaneFrame {
  Eigen::Vector3d normal, u, v;

  /// +y up, in-plane (x, z): the horizontal planes.
  static PlaneFrame horizontal();
  /// Normal along `direction` (normalised); u as close to +x as the normal allows.
  static PlaneFrame along(const Eigen::Vector3d& direction);

  Point2 project(const Eigen::Vector3d& p) const { return {p.dot(u), p.dot(v)}; }
  double level_of(const Eigen::Vector3d& p) const { return p.dot(normal); }
  Eigen::Vector3d lift(const Point2& q, double level) const { return q.x() * u + q.y() * v + level * normal; }
};

/// The cuts of one body by the planes of one frame.
class PlaneSlicer {
 public:
  /// Keeps references to `positions` and `triangles`: they must outlive the slicer.
  PlaneSlicer(const mesh::Points& positions, const mesh::Triangles& triangles, const PlaneFrame& frame);

  const PlaneFrame& frame() const { return frame_; }
  /// The loops (closed polylines, in-plane coordinates) where the plane at `level` meets the
  /// surface. Open chains (at holes in the mesh) are kept as loops closed by their gap.
  /// The result stays valid until the next call (the slicer keeps its last cut).
  const std::vector<Loop>& loops(double level) const;
  /// The range of levels the body spans.
  double lowest() const { return lowest_; }
  double highest() const { return highest_; }

 private:
  const mesh::Points& positions_;
  const mesh::Triangles& triangles_;
  PlaneFrame frame_;
  Eigen::VectorXd height_;        // each vertex's level
  double lowest_ = 0, highest_ = 0;
  // Built on the third cut (bin()): the triangles of bin b are
  // bin_triangles_[bin_start_[b] .. bin_start_[b+1]).
  void bin() const;
  std::vector<Loop> cut(double level) const;
  mutable double last_level_ = std::numeric_limits<double>::quiet_NaN();
  mutable std::vector<Loop> last_loops_;
  mutable int cuts_ = 0;
  mutable double bin_width_ = 0;
  mutable std::vector<int> bin_start_;
  mutable std::vector<int> bin_triangles_;
};

/// The loop that encloses `anchor` (the smallest, where loops nest), else the nearest one;
/// nullptr when there are no loops.
const Loop* loop_around(const std::vector<Loop>& loops, const Point2& anchor);
/// Distance from q to the closed polygon's boundary.
double distance_to_boundary(const Loop& polygon, const Point2& q);
/// Whether `q` lies inside the loop (even-odd rule).
bool encloses(const Loop& loop, const Point2& q);
/// The convex hull, counter-clockwise, without repeating the first point.
Loop convex_hull(Loop points);
/// A tape's length around the loop: its convex hull's perimeter.
double tape_length(const Loop& loop);
/// The loop's own perimeter (a contour that follows every hollow).
double contour_length(const Loop& loop);
double area(const Loop& loop);

}  // namespace bodyspace::anthropometry
