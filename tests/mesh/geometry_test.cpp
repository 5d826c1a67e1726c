#include <catch2/catch.hpp>

#include <cmath>

#include "helpers.h"
#include "mesh/geometry.h"
#include "mesh/topology.h"

using namespace bodyspace;

TEST_CASE("cube area, volume and outward normals", "[mesh][geometry]") {
  const mesh::Mesh cube = test::unit_cube();
  CHECK(mesh::surface_area(cube.positions, cube.triangles) == Approx(6.0));
  CHECK(mesh::enclosed_volume(cube.positions, cube.triangles) == Approx(1.0));
  const auto n = mesh::vertex_normals(cube.positions, cube.triangles);
  for (int i = 0; i < 8; ++i) {
    const Eigen::RowVector3d out = (cube.positions.row(i).array() - 0.5).matrix().normalized();
    CHECK(n.row(i).dot(out) > 0.9);
  }
  CHECK(mesh::vertex_areas(cube.positions, cube.triangles).sum() == Approx(6.0));
  const auto box = mesh::bounding_box(cube.positions);
  CHECK(box.extent() == Eigen::Vector3d(1, 1, 1));
}

TEST_CASE("a hole is capped before measuring volume", "[mesh][geometry][topology]") {
  mesh::Mesh cube = test::unit_cube();
  mesh::Triangles open = cube.triangles.bottomRows(10);  // the z = 0 face removed
  CHECK(mesh::boundary_edges(open).size() == 4);
  const auto loops = mesh::boundary_loops(open, 8);
  REQUIRE(loops.size() == 1);
  CHECK(loops[0].size() == 4);
  const auto on = mesh::boundary_vertices(open, 8);
  CHECK(std::count(on.begin(), on.end(), true) == 4);
  CHECK(mesh::enclosed_volume(cube.positions, open) == Approx(1.0));
  CHECK(mesh::surface_area(cube.positions, open) == Approx(5.0));
}

TEST_CASE("sphere volume and area converge to the continuum", "[mesh][geometry]") {
  const mesh::Mesh s = test::icosphere(4, 2.0);
  CHECK(mesh::enclosed_volume(s.positions, s.triangles) == Approx(4.0 / 3.0 * M_PI * 8).epsilon(0.01));
  CHECK(mesh::surface_area(s.positions, s.triangles) == Approx(4 * M_PI * 4).epsilon(0.01));
  CHECK(mesh::boundary_edges(s.triangles).empty());
  CHECK(mesh::unique_edges(s.triangles).size() == static_cast<size_t>(s.triangle_count()) * 3 / 2);
  const auto adj = mesh::vertex_adjacency(s.triangles, s.vertex_count());
  CHECK(adj.offsets[1] - adj.offsets[0] == 5);  // original icosahedron vertices keep valence 5
}

TEST_CASE("closest point on a triangle in each Voronoi region", "[mesh][geometry]") {
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  auto check = [&](Eigen::Vector3d p, Eigen::Vector3d expect) {
    const auto r = mesh::closest_point_on_triangle(p, a, b, c);
    CHECK((r.point - expect).norm() < 1e-12);
    const Eigen::Vector3d back = r.barycentric(0) * a + r.barycentric(1) * b + r.barycentric(2) * c;
    CHECK((back - r.point).norm() < 1e-12);
    CHECK(r.barycentric.minCoeff() >= 0);
    CHECK(r.barycentric.sum() == Approx(1.0));
  };
  check({0.2, 0.2, 5}, {0.2, 0.2, 0});     // inside
  check({-1, -1, 0}, a);                   // vertex regions
  check({2, -0.5, 0}, b);
  check({-0.1, 3, 1}, c);
  check({0.5, -2, 0}, {0.5, 0, 0});        // edge ab
  check({-2, 0.5, 0}, {0, 0.5, 0});        // edge ac
  check({1, 1, 0}, {0.5, 0.5, 0});         // edge bc
}

TEST_CASE("area distortion: a body scaled is not distorted, a squashed one is, and a collapsed triangle only at the worst", "[mesh][geometry]") {
  const mesh::Mesh sphere = test::icosphere(3, 0.3);
  const Eigen::VectorXd reference = mesh::triangle_areas(sphere.positions, sphere.triangles);
  CHECK(reference.sum() == Approx(mesh::surface_area(sphere.positions, sphere.triangles)));
  CHECK(mesh::area_distortion(reference, sphere.positions, sphere.triangles, 1) == Approx(1));
  // Twice the size everywhere: the shares stay.
  CHECK(mesh::area_distortion(reference, 2.0 * sphere.positions, sphere.triangles, 1) == Approx(1));
  // Squashed flat along one axis, the shares of the triangles facing it and those edge-on differ.
  mesh::Points squashed = sphere.positions;
  squashed.col(2) *= 0.5;
  const double worst = mesh::area_distortion(reference, squashed, sphere.triangles, 1);
  const double median = mesh::area_distortion(reference, squashed, sphere.triangles, 0.5);
  CHECK(worst > 1.3);
  CHECK(median < worst);
  CHECK(median >= 1);
  // One vertex pulled into its neighbour: its triangles collapse, and only the worst sees it.
  mesh::Points collapsed = sphere.positions;
  collapsed.row(sphere.triangles(0, 0)) = collapsed.row(sphere.triangles(0, 1));
  CHECK(std::isinf(mesh::area_distortion(reference, collapsed, sphere.triangles, 1)));
  CHECK(mesh::area_distortion(reference, collapsed, sphere.triangles, 0.99) < 1.1);
}
