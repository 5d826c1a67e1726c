#include <catch2/catch.hpp>

#include "common/errors.h"
#include "common/file_util.h"
#include "helpers.h"
#include "render/shaded_view.h"

using namespace bodyspace;

namespace {
int covered(const Image& img, int x0, int x1) {
  int n = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = x0; x < x1; ++x) n += img.at(x, y).r != 255 || img.at(x, y).g != 255;
  return n;
}
}  // namespace

TEST_CASE("a body is drawn standing, shaded, at the same scale in every view", "[render][data]") {
  const body::Template& t = test::makehuman().body_template();
  render::ViewOptions o;
  o.height = 300;
  o.views = {render::View::front, render::View::side};
  const Image img = render::render_bodies({t.mesh.positions}, t.mesh.triangles, o);
  CHECK(img.height() == 300);
  // The front view is wider than the side view (arms out), both are about 90% tall.
  int first_col = -1, last_col = -1;
  for (int x = 0; x < img.width(); ++x) {
    bool any = false;
    for (int y = 0; y < img.height(); ++y) any |= img.at(x, y).g != 255;
    if (any && first_col < 0) first_col = x;
    if (any) last_col = x;
  }
  CHECK(first_col > 0);
  CHECK(last_col < img.width() - 1);
  const int front = covered(img, 0, img.width() / 2), side = covered(img, img.width() / 2, img.width());
  CHECK(front > 5000);
  CHECK(side > 3000);
  // Shading varies over the body (it is not a flat silhouette).
  int darkest = 255, brightest = 0;
  for (const auto& p : img.pixels())
    if (p.g != 255) {
      darkest = std::min<int>(darkest, p.g);
      brightest = std::max<int>(brightest, p.g);
    }
  CHECK(brightest - darkest > 60);
}

TEST_CASE("render writes a PNG and refuses mixed topologies", "[render]") {
  test::TempDir dir;
  const mesh::Mesh cube = test::unit_cube();
  write_png(render::render_bodies({cube.positions}, cube.triangles), dir / "cube.png");
  const std::string png = read_file(dir / "cube.png");
  REQUIRE(png.size() > 8);
  CHECK(png.substr(1, 3) == "PNG");
  const mesh::Mesh sphere = test::icosphere(1);
  CHECK_THROWS_AS(render::render_bodies({cube.positions, sphere.positions}, cube.triangles), Error);
  CHECK_THROWS_AS(render::render_bodies({}, cube.triangles), Error);
  CHECK_THROWS_AS(render::render_bodies({mesh::Points(0, 3)}, mesh::Triangles(0, 3)), Error);  // an empty mesh: an error, not a crash
}

TEST_CASE("PNG files read back as written, broken ones name the file", "[common][png]") {
  test::TempDir dir;
  Image img(5, 3);
  img.at(2, 1) = {10, 20, 30};
  write_png(img, dir / "a.png");
  const Image back = read_png(dir / "a.png");
  REQUIRE(back.width() == 5);
  REQUIRE(back.height() == 3);
  CHECK(back.at(2, 1).g == 20);
  CHECK(back.at(0, 0).r == 255);
  test::write_text(dir / "b.png", "not a png at all");
  CHECK_THROWS_WITH(read_png(dir / "b.png"), Catch::Matchers::Contains("b.png") && Catch::Matchers::Contains("not a PNG"));
  const std::string good = read_file(dir / "a.png");
  test::write_text(dir / "c.png", good.substr(0, good.size() / 2));
  CHECK_THROWS_WITH(read_png(dir / "c.png"), Catch::Matchers::Contains("c.png"));
  CHECK_THROWS_WITH(read_png(dir / "missing.png"), Catch::Matchers::Contains("missing.png"));
}
