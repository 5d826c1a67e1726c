#include <catch2/catch.hpp>

#include "common/random.h"
#include "helpers.h"
#include "mesh/geometry.h"
#include "spatial/triangle_bvh.h"

using namespace bodyspace;

TEST_CASE("rays hit the cube where they should", "[spatial][bvh]") {
  const mesh::Mesh cube = test::unit_cube();
  const spatial::TriangleBvh bvh(cube.positions, cube.triangles);
  const auto hit = bvh.intersect({0.3, 0.4, 5}, {0, 0, -1});
  REQUIRE(hit.hit);
  CHECK(hit.t == Approx(4.0));
  CHECK((hit.point - Eigen::Vector3d(0.3, 0.4, 1)).norm() < 1e-6);
  CHECK(hit.barycentric.sum() == Approx(1.0));
  CHECK_FALSE(bvh.intersect({2, 2, 5}, {0, 0, -1}).hit);
  CHECK_FALSE(bvh.intersect({0.3, 0.4, 5}, {0, 0, -1}, 0, 3.5).hit);
  CHECK(bvh.occluded({0.5, 0.5, 5}, {0, 0, -1}, 0, 10));
  CHECK_FALSE(bvh.occluded({0.5, 0.5, 5}, {0, 0, -1}, 0, 3));
}

TEST_CASE("closest points agree with a brute-force search", "[spatial][bvh]") {
  const mesh::Mesh s = test::icosphere(3, 1.0);
  const spatial::TriangleBvh bvh(s.positions, s.triangles);
  Random rng(11);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d p(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-2, 2));
    double best = 1e300;
    for (int f = 0; f < s.triangle_count(); ++f) {
      const auto cp = mesh::closest_point_on_triangle(p, s.positions.row(s.triangles(f, 0)).transpose(),
                                                      s.positions.row(s.triangles(f, 1)).transpose(),
                                                      s.positions.row(s.triangles(f, 2)).transpose());
      best = std::min(best, (cp.point - p).norm());
    }
    const auto got = bvh.closest_point(p);
    REQUIRE(got.found());
    CHECK(got.distance == Approx(best).margin(1e-9));
    CHECK((got.point - p).norm() == Approx(got.distance).margin(1e-12));
    CHECK_FALSE(got.on_boundary);
  }
  CHECK_FALSE(bvh.closest_point({5, 0, 0}, 1.0).found());
}

TEST_CASE("closest points on a hole's rim are flagged as boundary", "[spatial][bvh]") {
  const mesh::Mesh cube = test::unit_cube();
  const mesh::Triangles open = cube.triangles.bottomRows(10);  // no z = 0 face
  const spatial::TriangleBvh bvh(cube.positions, open);
  // Below the missing face, the nearest surface is the rim of the hole.
  const auto under = bvh.closest_point({0.5, 0.5, -0.3});
  REQUIRE(under.found());
  CHECK(under.on_boundary);
  CHECK(under.point(2) == Approx(0.0).margin(1e-12));
  // Beside a side face, away from the rim: inside a face, not on the boundary.
  const auto side = bvh.closest_point({1.4, 0.5, 0.5});
  CHECK_FALSE(side.on_boundary);
  CHECK(side.distance == Approx(0.4));
}
