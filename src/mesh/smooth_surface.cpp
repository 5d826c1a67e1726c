#include "mesh/smooth_surface.h"

#include <string>

#include "common/errors.h"
#include "mesh/geometry.h"

namespace bodyspace::mesh {

namespace {

using V3 = Eigen::Vector3d;

// The control net of one PN triangle (corners p0, p1, p2 with normals n0, n1, n2).
struct PnPatch {
  V3 b300, b030, b003, b210, b120, b021, b012, b102, b201, b111;

  PnPatch(const V3& p0, const V3& p1, const V3& p2, const V3& n0, const V3& n1, const V3& n2) {
    // An edge's inner control points: the ends' thirds, pulled onto each end's tangent plane.
    auto edge = [](const V3& a, const V3& b, const V3& na) { return (2 * a + b - (b - a).dot(na) * na) / 3; };
    b300 = p0, b030 = p1, b003 = p2;
    b210 = edge(p0, p1, n0), b120 = edge(p1, p0, n1);
    b021 = edge(p1, p2, n1), b012 = edge(p2, p1, n2);
    b102 = edge(p2, p0, n2), b201 = edge(p0, p2, n0);
    const V3 e = (b210 + b120 + b021 + b012 + b102 + b201) / 6;
    const V3 v = (p0 + p1 + p2) / 3;
    b111 = e + (e - v) / 2;
  }

  // Barycentric (w, u, v) for corners (p0, p1, p2).
  V3 at(double w, double u, double v) const {
    return b300 * (w * w * w) + b030 * (u * u * u) + b003 * (v * v * v) + b210 * (3 * w * w * u) + b120 * (3 * w * u * u) +
           b201 * (3 * w * w * v) + b021 * (3 * u * u * v) + b102 * (3 * w * v * v) + b012 * (3 * u * v * v) +
           b111 * (6 * w * u * v);
  }
};

}  // namespace

SmoothTessellation smooth_tessellation(const Points& positions, const Triangles& triangles, int segments) {
  if (segments < 1) throw_usage("smooth_tessellation: segments must be >= 1, not " + std::to_string(segments));
  const Points normals = vertex_normals(positions, triangles);
  const int s = segments;
  const int per_vertices = (s + 1) * (s + 2) / 2;
  const int per_triangles = s * s;
  const Eigen::Index f = triangles.rows();
  SmoothTessellation out;
  out.positions.resize(f * per_vertices, 3);
  out.triangles.resize(f * per_triangles, 3);
  out.parent.resize(static_cast<size_t>(f * per_triangles));
  // Grid point (i, j), i along p0->p1, j along p0->p2, i + j <= s: row-major within the patch.
  auto grid = [s](int i, int j) { return j * (s + 1) - j * (j - 1) / 2 + i; };
  for (Eigen::Index t = 0; t < f; ++t) {
    const int a = triangles(t, 0), b = triangles(t, 1), c = triangles(t, 2);
    const PnPatch patch(positions.row(a).transpose(), positions.row(b).transpose(), positions.row(c).transpose(),
                        normals.row(a).transpose(), normals.row(b).transpose(), normals.row(c).transpose());
    const auto base = static_cast<int>(t * per_vertices);
    for (int j = 0; j <= s; ++j)
      for (int i = 0; i + j <= s; ++i) {
        const double u = static_cast<double>(i) / s, v = static_cast<double>(j) / s;
        out.positions.row(base + grid(i, j)) = patch.at(1 - u - v, u, v).transpose();
      }
    auto k = static_cast<int>(t * per_triangles);
    for (int j = 0; j < s; ++j)
      for (int i = 0; i + j < s; ++i) {
        out.triangles.row(k) << base + grid(i, j), base + grid(i + 1, j), base + grid(i, j + 1);
        out.parent[static_cast<size_t>(k++)] = static_cast<int>(t);
        if (i + j + 1 < s) {
          out.triangles.row(k) << base + grid(i + 1, j), base + grid(i + 1, j + 1), base + grid(i, j + 1);
          out.parent[static_cast<size_t>(k++)] = static_cast<int>(t);
        }
      }
  }
  return out;
}

}  // namespace bodyspace::mesh
