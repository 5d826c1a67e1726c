// Differential and integral geometry of a triangle mesh: normals, areas, enclosed volume,
// bounding boxes, and the closest point on a triangle (the kernel of every closest-point query).
#pragma once
#include <vector>
#include <Eigen/Core>

#include "mesh/mesh.h"

namespace bodyspace::mesh {

/// Unit face normals (f x 3); degenerate triangles get a zero normal.
Points face_normals(const Points& positions, const Triangles& triangles);

/// Area-weighted unit vertex normals (n x 3); isolated vertices get a zero normal.
Points vertex_normals(const Points& positions, const Triangles& triangles);

/// Total area of the triangles, in square units of the positions (m^2 for metres).
double surface_area(const Points& positions, const Triangles& triangles);

/// Each triangle's area (f).
Eigen::VectorXd triangle_areas(const Points& positions, const Triangles& triangles);

/// How much `body`'s triangles are distorted in area against `reference`'s (same topology): each
/// triangle's factor, either way, by which its share of the whole surface grew or shrank (so
/// that a body twice the size is not distorted), and the factor that a share `quantile` of the
/// triangles stays within (1: the worst triangle; 0.999 leaves out the few that a crumpled toe
/// or ear collapses). Triangles degenerate in the reference (under 1e-6 of the mean area) are
/// left out. 1 for a body of the reference's shape; a collapsed triangle's factor is infinite.
double area_distortion(const Eigen::VectorXd& reference_areas, const Points& body, const Triangles& triangles, double quantile);

/// Per-vertex area: a third of the area of every incident triangle (sums to the total).
Eigen::VectorXd vertex_areas(const Points& positions, const Triangles& triangles);

/// Volume enclosed by the surface, with every boundary loop capped by a fan around its
/// centroid first (so a body open at the eyes and mouth, or a scan with holes, still has
/// a volume). Positive for outward-oriented surfaces.
double enclosed_volume(const Points& positions, const Triangles& triangles);
/// Triangles whose normal in `after` points against their normal in `before` (same topology):
/// the faces a deformation turned inside out.
int flipped_triangles(const Points& before, const Points& after, const Triangles& triangles);
/// The same with the boundary loops known (boundary_loops of the triangles): for many bodies
/// of one template, where finding the loops each time would cost more than the volume.
double enclosed_volume(const Points& positions, const Triangles& triangles, const std::vector<std::vector<int>>& boundary);

struct BoundingBox {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
  Eigen::Vector3d extent() const { return max - min; }
};

/// Axis-aligned bounding box of the positions (zero box when empty).
BoundingBox bounding_box(const Points& positions);

/// The closest point to `p` on triangle (a, b, c), with its barycentric coordinates
/// (weights of a, b, c; they sum to 1 and are all >= 0).
struct TrianglePoint {
  Eigen::Vector3d point;
  Eigen::Vector3d barycentric;
};
TrianglePoint closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                        const Eigen::Vector3d& b, const Eigen::Vector3d& c);

}  // namespace bodyspace::mesh
