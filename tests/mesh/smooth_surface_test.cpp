// The smooth surface a mesh stands for (curved PN triangles): it passes through the mesh's
// vertices, its patches meet along shared edges, and on a sphere it lies much nearer the
// sphere than the facets do, on both sides of them.
#include <catch2/catch.hpp>

#include <cmath>

#include "common/errors.h"
#include "helpers.h"
#include "mesh/geometry.h"
#include "mesh/smooth_surface.h"

namespace mesh = bodyspace::mesh;
namespace test = bodyspace::test;

namespace {

// The largest distance of any point from the unit sphere.
double worst_off_sphere(const mesh::Points& p) {
  double worst = 0;
  for (Eigen::Index i = 0; i < p.rows(); ++i) worst = std::max(worst, std::abs(p.row(i).norm() - 1));
  return worst;
}

}  // namespace

TEST_CASE("the smooth surface passes through the vertices and lies on a sphere far nearer than its facets", "[mesh]") {
  const mesh::Mesh ball = test::icosphere(2);  // 162 vertices: facets about 0.3 across
  const auto flat = mesh::smooth_tessellation(ball.positions, ball.triangles, 1);
  CHECK(flat.positions.rows() == 3 * ball.triangles.rows());
  CHECK(flat.triangles.rows() == ball.triangles.rows());

  const int s = 4;
  const auto skin = mesh::smooth_tessellation(ball.positions, ball.triangles, s);
  REQUIRE(skin.triangles.rows() == s * s * ball.triangles.rows());
  REQUIRE(skin.parent.size() == static_cast<size_t>(skin.triangles.rows()));
  // Each patch starts at its triangle's corners.
  const int per = (s + 1) * (s + 2) / 2;
  for (Eigen::Index t = 0; t < ball.triangles.rows(); ++t) {
    CHECK((skin.positions.row(t * per) - ball.positions.row(ball.triangles(t, 0))).norm() < 1e-15);
    CHECK((skin.positions.row(t * per + s) - ball.positions.row(ball.triangles(t, 1))).norm() < 1e-15);
    CHECK((skin.positions.row(t * per + per - 1) - ball.positions.row(ball.triangles(t, 2))).norm() < 1e-15);
  }
  // The same subdivision of the flat facets sags inside the sphere by up to 1 - cos(half an
  // edge's angle); the patches come within a small share of that.
  mesh::Points facets(skin.positions.rows(), 3);
  for (Eigen::Index t = 0; t < ball.triangles.rows(); ++t)
    for (int j = 0, k = 0; j <= s; ++j)
      for (int i = 0; i + j <= s; ++i, ++k) {
        const double u = static_cast<double>(i) / s, v = static_cast<double>(j) / s;
        facets.row(t * per + k) = (1 - u - v) * ball.positions.row(ball.triangles(t, 0)) +
                                  u * ball.positions.row(ball.triangles(t, 1)) + v * ball.positions.row(ball.triangles(t, 2));
      }
  const double sag = worst_off_sphere(facets), off = worst_off_sphere(skin.positions);
  INFO("facets " << sag << ", patches " << off);
  CHECK(sag > 0.01);
  CHECK(off < 0.15 * sag);
  // Every sub-facet faces the way its triangle does.
  const mesh::Points n = mesh::face_normals(skin.positions, skin.triangles);
  const mesh::Points parent_n = mesh::face_normals(ball.positions, ball.triangles);
  for (Eigen::Index k = 0; k < skin.triangles.rows(); ++k)
    CHECK(n.row(k).dot(parent_n.row(skin.parent[static_cast<size_t>(k)])) > 0.9);
}

TEST_CASE("neighbouring patches meet along their shared edge", "[mesh]") {
  const mesh::Mesh ball = test::icosphere(1);
  const int s = 3;
  const auto skin = mesh::smooth_tessellation(ball.positions, ball.triangles, s);
  // Every patch's points along each of its edges, matched to the same edge of the neighbour:
  // the curve of an edge depends on its two ends only.
  const int per = (s + 1) * (s + 2) / 2;
  auto grid = [s](int i, int j) { return j * (s + 1) - j * (j - 1) / 2 + i; };
  int matched = 0;
  for (Eigen::Index t = 0; t < ball.triangles.rows(); ++t)
    for (Eigen::Index o = 0; o < ball.triangles.rows(); ++o) {
      if (o == t) continue;
      // The edge from corner 0 to corner 1 of t, if o has it (in the other direction).
      const int a = ball.triangles(t, 0), b = ball.triangles(t, 1);
      for (int e = 0; e < 3; ++e) {
        if (ball.triangles(o, e) != b || ball.triangles(o, (e + 1) % 3) != a) continue;
        for (int i = 0; i <= s; ++i) {
          const Eigen::RowVector3d p = skin.positions.row(t * per + grid(i, 0));
          double nearest = 1;
          for (int k = 0; k < per; ++k) nearest = std::min(nearest, (skin.positions.row(o * per + k) - p).norm());
          CHECK(nearest < 1e-12);
          ++matched;
        }
      }
    }
  CHECK(matched == static_cast<int>(ball.triangles.rows()) * (s + 1));
  CHECK_THROWS_AS(mesh::smooth_tessellation(ball.positions, ball.triangles, 0), bodyspace::Error);
}
