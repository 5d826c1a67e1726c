#include "mesh/geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include "mesh/topology.h"

namespace bodyspace::mesh {
namespace {
Eigen::Vector3d row3(const Points& p, int i) { return p.row(i).transpose(); }
}  // namespace

Points face_normals(const Points& positions, const Triangles& triangles) {
  Points n(triangles.rows(), 3);
  for (Eigen::Index f = 0; f < triangles.rows(); ++f) {
    const Eigen::Vector3d a = row3(positions, triangles(f, 0)), b = row3(positions, triangles(f, 1)),
                          c = row3(positions, triangles(f, 2));
    const Eigen::Vector3d cr = (b - a).cross(c - a);
    const double len = cr.norm();
    n.row(f) = len > 0 ? Eigen::RowVector3d((cr / len).transpose()) : Eigen::RowVector3d::Zero();
  }
  return n;
}

Points vertex_normals(const Points& positions, const Triangles& triangles) {
  Points n = Points::Zero(positions.rows(), 3);
  for (Eigen::Index f = 0; f < triangles.rows(); ++f) {
    const Eigen::Vector3d a = row3(positions, triangles(f, 0)), b = row3(positions, triangles(f, 1)),
                          c = row3(positions, triangles(f, 2));
    // The unnormalised cross product weighs each face by twice its area.
    const Eigen::RowVector3d cr = (b - a).cross(c - a).transpose();
    for (int k = 0; k < 3; ++k) n.row(triangles(f, k)) += cr;
  }
  for (Eigen::Index i = 0; i < n.rows(); ++i) {
    const double len = n.row(i).norm();
    if (len > 0) n.row(i) /= len;
  }
  return n;
}

double surface_area(const Points& positions, const Triangles& triangles) {
  double area = 0;
  for (Eigen::Index f = 0; f < triangles.rows(); ++f) {
    const Eigen::Vector3d a = row3(positions, triangles(f, 0)), b = row3(positions, triangles(f, 1)),
                          c = row3(positions, triangles(f, 2));
    area += 0.5 * (b - a).cross(c - a).norm();
  }
  return area;
}

Eigen::VectorXd triangle_areas(const Points& positions, const Triangles& triangles) {
  Eigen::VectorXd areas(triangles.rows());
  for (Eigen::Index f = 0; f < triangles.rows(); ++f) {
    const Eigen::Vector3d a = row3(positions, triangles(f, 0)), b = row3(positions, triangles(f, 1)),
                          c = row3(positions, triangles(f, 2));
    areas(f) = 0.5 * (b - a).cross(c - a).norm();
  }
  return areas;
}

double area_distortion(const Eigen::VectorXd& reference_areas, const Points& body, const Triangles& triangles, double quantile) {
  const Eigen::VectorXd areas = triangle_areas(body, triangles);
  const double reference_total = reference_areas.sum(), total = areas.sum();
  constexpr double kInfinite = std::numeric_limits<double>::infinity();
  if (!(total > 0) || !(reference_total > 0)) return kInfinite;
  const double floor = 1e-6 * reference_total / static_cast<double>(std::max<Eigen::Index>(1, reference_areas.size()));
  std::vector<double> factors;
  factors.reserve(static_cast<std::size_t>(areas.size()));
  for (Eigen::Index f = 0; f < areas.size(); ++f) {
    if (reference_areas(f) < floor) continue;
    const double ratio = (areas(f) / total) / (reference_areas(f) / reference_total);
    factors.push_back(ratio > 0 ? std::max(ratio, 1 / ratio) : kInfinite);
  }
  if (factors.empty()) return 1;
  const auto at = static_cast<std::ptrdiff_t>(std::lround(std::clamp(quantile, 0.0, 1.0) * static_cast<double>(factors.size() - 1)));
  std::nth_element(factors.begin(), factors.begin() + at, factors.end());
  return factors[static_cast<std::size_t>(at)];
}

Eigen::VectorXd vertex_areas(const Points& positions, const Triangles& triangles) {
  Eigen::VectorXd areas = Eigen::VectorXd::Zero(positions.rows());
  for (Eigen::Index f = 0; f < triangles.rows(); ++f) {
    const Eigen::Vector3d a = row3(positions, triangles(f, 0)), b = row3(positions, triangles(f, 1)),
                          c = row3(positions, triangles(f, 2));
    const double third = (b - a).cross(c - a).norm() / 6.0;
    for (int k = 0; k < 3; ++k) areas(triangles(f, k)) += third;
  }
  return areas;
}

int flipped_triangles(const Points& before, const Points& after, const Triangles& triangles) {
  int flipped = 0;
  for (Eigen::Index f = 0; f < triangles.rows(); ++f) {
    auto normal = [&](const Points& p) {
      const Eigen::Vector3d a = p.row(triangles(f, 0)).transpose(), b = p.row(triangles(f, 1)).transpose(), c = p.row(triangles(f, 2)).transpose();
      return Eigen::Vector3d((b - a).cross(c - a));
    };
    flipped += normal(before).dot(normal(after)) < 0;
  }
  return flipped;
}

double enclosed_volume(const Points& positions, const Triangles& triangles) {
  return enclosed_volume(positions, triangles, boundary_loops(triangles, static_cast<int>(positions.rows())));
}

double enclosed_volume(const Points& positions, const Triangles& triangles, const std::vector<std::vector<int>>& boundary) {
  // Divergence theorem: V = 1/6 sum over triangles of a . (b x c), taken about the
  // centroid so that large coordinates do not cost precision.
  const Eigen::Vector3d origin = positions.rows() ? Eigen::Vector3d(positions.colwise().mean().transpose())
                                                  : Eigen::Vector3d::Zero();
  auto signed_tet = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
    return (a - origin).dot((b - origin).cross(c - origin)) / 6.0;
  };
  double volume = 0;
  for (Eigen::Index f = 0; f < triangles.rows(); ++f)
    volume += signed_tet(row3(positions, triangles(f, 0)), row3(positions, triangles(f, 1)),
                         row3(positions, triangles(f, 2)));
  // A boundary loop runs along the boundary half-edges, which are oriented like their
  // faces; the cap must run the other way to close the surface consistently.
  for (const std::vector<int>& loop : boundary) {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (int v : loop) centre += row3(positions, v);
    centre /= static_cast<double>(loop.size());
    for (size_t k = 0; k < loop.size(); ++k) {
      const int a = loop[k], b = loop[(k + 1) % loop.size()];
      volume += signed_tet(centre, row3(positions, b), row3(positions, a));
    }
  }
  return volume;
}

BoundingBox bounding_box(const Points& positions) {
  BoundingBox box;
  if (positions.rows() == 0) return box;
  box.min = positions.colwise().minCoeff().transpose();
  box.max = positions.colwise().maxCoeff().transpose();
  return box;
}

TrianglePoint closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                        const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  // Voronoi-region walk (Ericson, Real-Time Collision Detection, 5.1.5).
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return {a, {1, 0, 0}};
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return {b, {0, 1, 0}};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double v = d1 / (d1 - d3);
    return {a + v * ab, {1 - v, v, 0}};
  }
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return {c, {0, 0, 1}};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double w = d2 / (d2 - d6);
    return {a + w * ac, {1 - w, 0, w}};
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {b + w * (c - b), {0, 1 - w, w}};
  }
  const double denom = va + vb + vc;
  if (denom <= 0) return {a, {1, 0, 0}};  // degenerate triangle: any corner is as close
  const double v = vb / denom, w = vc / denom;
  return {a + ab * v + ac * w, {1 - v - w, v, w}};
}

}  // namespace bodyspace::mesh
