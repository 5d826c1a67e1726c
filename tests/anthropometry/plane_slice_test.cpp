// Cuts of simple shapes whose answers are known: a tube's loop is a circle (a tape's length
// 2 pi r), two tubes give two loops and the one around an anchor is chosen, a star-shaped
// prism shows a tape spanning its hollows, and a vertex lying exactly on the plane gives no
// doubled points.
#include <catch2/catch.hpp>

#include <cmath>

#include "anthropometry/plane_slice.h"
#include "anthropometry/profile.h"

using namespace bodyspace;
using namespace bodyspace::anthropometry;

namespace {

// An open tube along y: `sides` around, `rings` up, radius(angle) given, centred at (cx, cz).
template <typename Radius>
void add_tube(mesh::Points& p, std::vector<Eigen::Vector3i>& tris, int sides, int rings, double height, double cx, double cz, Radius radius) {
  const int base = static_cast<int>(p.rows());
  p.conservativeResize(base + sides * rings, 3);
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < sides; ++s) {
      const double a = 2 * M_PI * s / sides;
      p.row(base + r * sides + s) << cx + radius(a) * std::cos(a), height * r / (rings - 1), cz + radius(a) * std::sin(a);
    }
  for (int r = 0; r + 1 < rings; ++r)
    for (int s = 0; s < sides; ++s) {
      const int a = base + r * sides + s, b = base + r * sides + (s + 1) % sides, c = a + sides, d = b + sides;
      tris.emplace_back(a, b, d);
      tris.emplace_back(a, d, c);
    }
}

mesh::Triangles to_triangles(const std::vector<Eigen::Vector3i>& tris) {
  mesh::Triangles t(static_cast<Eigen::Index>(tris.size()), 3);
  for (std::size_t i = 0; i < tris.size(); ++i) t.row(static_cast<Eigen::Index>(i)) = tris[i].transpose();
  return t;
}

}  // namespace

TEST_CASE("a tube's horizontal cut is one loop whose tape length is its circumference", "[anthropometry]") {
  mesh::Points p(0, 3);
  std::vector<Eigen::Vector3i> tris;
  add_tube(p, tris, 256, 11, 1.0, 0, 0, [](double) { return 0.15; });
  const mesh::Triangles t = to_triangles(tris);
  const PlaneSlicer s(p, t, PlaneFrame::horizontal());
  for (double y : {0.05, 0.333, 0.5, 0.95}) {
    const auto loops = s.loops(y);
    REQUIRE(loops.size() == 1);
    // A 256-gon's perimeter is within 0.01 % of the circle's.
    CHECK(tape_length(loops[0]) == Approx(2 * M_PI * 0.15).epsilon(1e-4));
    CHECK(contour_length(loops[0]) == Approx(tape_length(loops[0])).epsilon(1e-9));
  }
  CHECK(s.loops(1.5).empty());
  CHECK(s.loops(-0.1).empty());
}

TEST_CASE("a cut chooses the loop around its anchor among several", "[anthropometry]") {
  mesh::Points p(0, 3);
  std::vector<Eigen::Vector3i> tris;
  add_tube(p, tris, 64, 5, 1.0, -0.2, 0, [](double) { return 0.05; });
  add_tube(p, tris, 64, 5, 1.0, 0.2, 0, [](double) { return 0.08; });
  const mesh::Triangles t = to_triangles(tris);
  const PlaneSlicer s(p, t, PlaneFrame::horizontal());
  const auto loops = s.loops(0.4);
  REQUIRE(loops.size() == 2);
  const Loop* left = loop_around(loops, Point2(-0.2, 0));
  const Loop* right = loop_around(loops, Point2(0.21, 0.01));
  REQUIRE(left != nullptr);
  REQUIRE(right != nullptr);
  CHECK(tape_length(*left) == Approx(2 * M_PI * 0.05).epsilon(2e-3));
  CHECK(tape_length(*right) == Approx(2 * M_PI * 0.08).epsilon(2e-3));
  // Outside both, the nearer one.
  CHECK(loop_around(loops, Point2(0.5, 0)) == right);
}

TEST_CASE("a tape spans a loop's hollows where its contour follows them", "[anthropometry]") {
  mesh::Points p(0, 3);
  std::vector<Eigen::Vector3i> tris;
  // A five-pointed star: radius 0.1 at the tips, 0.05 in the hollows.
  add_tube(p, tris, 200, 4, 1.0, 0, 0, [](double a) { return 0.075 + 0.025 * std::cos(5 * a); });
  const mesh::Triangles t = to_triangles(tris);
  const PlaneSlicer s(p, t, PlaneFrame::horizontal());
  const auto loops = s.loops(0.5);
  REQUIRE(loops.size() == 1);
  CHECK(contour_length(loops[0]) > tape_length(loops[0]) * 1.1);
  // The hull passes over the tips: longer than the hollows' circle, shorter than the tips'.
  CHECK(tape_length(loops[0]) > 2 * M_PI * 0.075);
  CHECK(tape_length(loops[0]) < 2 * M_PI * 0.1);
}

TEST_CASE("a plane through the mesh's vertices gives each crossing point once", "[anthropometry]") {
  mesh::Points p(0, 3);
  std::vector<Eigen::Vector3i> tris;
  add_tube(p, tris, 32, 5, 1.0, 0, 0, [](double) { return 0.1; });
  const mesh::Triangles t = to_triangles(tris);
  const PlaneSlicer s(p, t, PlaneFrame::horizontal());
  const auto loops = s.loops(0.5);  // ring 2 lies exactly at y = 0.5
  REQUIRE(loops.size() == 1);
  CHECK(loops[0].size() == 32);
  for (std::size_t i = 0; i < loops[0].size(); ++i) CHECK((loops[0][i] - loops[0][(i + 1) % loops[0].size()]).norm() > 1e-6);
  CHECK(tape_length(loops[0]) == Approx(32 * 2 * 0.1 * std::sin(M_PI / 32)).epsilon(1e-9));
}

TEST_CASE("a tilted frame cuts a tube across its axis", "[anthropometry]") {
  mesh::Points p(0, 3);
  std::vector<Eigen::Vector3i> tris;
  add_tube(p, tris, 128, 21, 1.0, 0, 0, [](double) { return 0.1; });
  // Tilt the tube 40 degrees about z; its axis is then (-sin, cos, 0).
  const double a = 40 * M_PI / 180;
  Eigen::Matrix3d r;
  r << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
  const mesh::Points tilted = p * r.transpose();
  const mesh::Triangles t = to_triangles(tris);
  const Eigen::Vector3d axis = r * Eigen::Vector3d::UnitY();
  const PlaneSlicer across(tilted, t, PlaneFrame::along(axis));
  const auto loops = across.loops(0.5);
  REQUIRE(loops.size() == 1);
  CHECK(tape_length(loops[0]) == Approx(2 * M_PI * 0.1).epsilon(1e-3));
  // A horizontal cut of the tilted tube is an ellipse, longer by about 1/cos(40 deg) along one axis.
  const PlaneSlicer level(tilted, t, PlaneFrame::horizontal());
  CHECK(tape_length(level.loops(0.4)[0]) > tape_length(loops[0]) * 1.1);
}

TEST_CASE("profiles: a band's arc ends on its edges, a rounded corner is found where it bends", "[anthropometry]") {
  // A circle of radius 0.1 sampled coarsely: the arc of its left half between v = -0.05 and 0.05.
  Loop circle;
  for (int i = 0; i < 40; ++i) circle.emplace_back(0.1 * std::cos(2 * M_PI * i / 40 + 0.01), 0.1 * std::sin(2 * M_PI * i / 40 + 0.01));
  const Loop arc = band_arc(circle, -0.05, 0.05, Side::below_split, 0.0);
  REQUIRE(arc.size() > 3);
  CHECK(std::min(arc.front().y(), arc.back().y()) == Approx(-0.05).margin(1e-12));
  CHECK(std::max(arc.front().y(), arc.back().y()) == Approx(0.05).margin(1e-12));
  for (const Point2& q : arc) CHECK(q.x() < 0);
  // An L: down a wall, a rounded corner (radius 2 cm) at (0, 0), out along the floor.
  Loop l;
  for (double y = 0.3; y > 0.02; y -= 0.007) l.emplace_back(0.0, y);
  for (int i = 0; i <= 10; ++i) {
    const double t = M_PI / 2 * i / 10;
    l.emplace_back(0.02 - 0.02 * std::cos(t), 0.02 - 0.02 * std::sin(t));
  }
  for (double x = 0.03; x < 0.3; x += 0.009) l.emplace_back(x, 0.0);
  const auto bend = sharpest_bend(l, Point2(-1, -1));
  REQUIRE(bend.has_value());
  CHECK((*bend - Point2(0.02 - 0.02 * std::cos(M_PI / 4), 0.02 - 0.02 * std::sin(M_PI / 4))).norm() < 0.004);
  // Its tip points down and out; asked for a tip pointing the other way, there is none.
  CHECK_FALSE(sharpest_bend(l, Point2(1, 1)).has_value());
  // Unless the least bend against it is asked for: somewhere straight, away from the corner.
  const auto flat = sharpest_bend(l, Point2(1, 1), 0.008, /*or_least_against=*/true);
  REQUIRE(flat.has_value());
  CHECK((*flat - Point2(0.006, 0.006)).norm() > 0.03);
  // The L bounds a convex region: a tape laid over it follows it. Over a hollow, it spans it.
  CHECK(arc_length(l, true) == Approx(arc_length(l, false)).epsilon(0.01));
  const Loop hollow = {{0, 0}, {0.1, 0.1}, {0.2, 0.05}, {0.3, 0.1}, {0.4, 0}};
  CHECK(arc_length(hollow, true) < arc_length(hollow, false) - 0.01);
  CHECK(arc_length(l, false) > 0.55);
}
