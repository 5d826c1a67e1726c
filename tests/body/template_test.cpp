#include <catch2/catch.hpp>

#include <cstdlib>

#include "body/data_dir.h"
#include "common/errors.h"
#include "helpers.h"
#include "mesh/geometry.h"
#include "mesh/topology.h"

using namespace bodyspace;
using Catch::Matchers::Contains;

TEST_CASE("the template is base.obj's body group in metres", "[body][template][data]") {
  const auto& model = test::makehuman();
  const body::Template& t = model.body_template();
  CHECK(t.vertex_count() == 13380);
  CHECK(t.mesh.triangle_count() == 26756);
  CHECK(model.base_vertex_count() == 19158);
  const auto box = mesh::bounding_box(t.mesh.positions);
  CHECK(box.extent()(1) == Approx(1.666).margin(0.01));  // the neutral MakeHuman is 1.67 m
  CHECK(box.extent()(2) < 0.5);
  // Closed and outward-oriented: no boundary, and a positive volume of a human size.
  CHECK(mesh::boundary_edges(t.mesh.triangles).empty());
  const double volume = mesh::enclosed_volume(t.mesh.positions, t.mesh.triangles);
  CHECK(volume > 0.04);
  CHECK(volume < 0.09);
  // Body vertices are base vertices 0..13379 in file order.
  CHECK(t.mesh.positions == model.base_positions().topRows(13380));
}

TEST_CASE("the template has one UV per vertex and records the seams", "[body][template][data]") {
  const body::Template& t = test::makehuman().body_template();
  REQUIRE(t.mesh.has_uvs());
  CHECK(t.mesh.uvs.minCoeff() >= 0.0);
  CHECK(t.mesh.uvs.maxCoeff() <= 1.0);
  CHECK(!t.seam_vertices.empty());
  CHECK(t.seam_vertices.size() < 2000);
  REQUIRE(t.corner_texcoords.rows() == t.mesh.triangle_count());
  // A vertex off the seams has the same UV at every corner.
  std::vector<bool> seam(static_cast<size_t>(t.vertex_count()), false);
  for (int v : t.seam_vertices) seam[static_cast<size_t>(v)] = true;
  int mismatches = 0;
  for (int f = 0; f < t.mesh.triangle_count(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int v = t.mesh.triangles(f, k);
      if (!seam[static_cast<size_t>(v)] && t.texcoords.row(t.corner_texcoords(f, k)) != t.mesh.uvs.row(v)) ++mismatches;
    }
  CHECK(mismatches == 0);
}

TEST_CASE("joints are symmetric and sit inside the body", "[body][skeleton][data]") {
  const body::Template& t = test::makehuman().body_template();
  CHECK(t.rest_bone_heads.size() == 163);
  for (const auto& [name, head] : t.rest_bone_heads) {
    if (name.size() > 2 && name.substr(name.size() - 2) == ".L") {
      const auto other = t.rest_bone_heads.at(name.substr(0, name.size() - 2) + ".R");
      CHECK(std::abs(head(0) + other(0)) < 2e-3);
      CHECK(std::abs(head(1) - other(1)) < 2e-3);
    }
  }
  const auto box = mesh::bounding_box(t.mesh.positions);
  const Eigen::Vector3d knee = t.rest_bone_heads.at("lowerleg01.L");
  CHECK(knee(0) > 0);  // the subject's left is +x
  CHECK((knee(1) - box.min(1)) / box.extent()(1) == Approx(0.27).margin(0.03));
}

TEST_CASE("a missing data folder is a clear data error", "[body][data_dir][errors]") {
  try {
    body::find_makehuman_data(std::filesystem::path("/nonexistent/makehuman"));
    FAIL("no error");
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::data);
    CHECK_THAT(e.what(), Contains("/nonexistent/makehuman") && Contains("--data"));
  }
  test::TempDir empty;
  CHECK_THROWS_WITH(body::find_makehuman_data(empty.path()), Contains(empty.path().string()));
}

TEST_CASE("the program takes the data folder from $BODYSPACE_MAKEHUMAN_DATA", "[body][data_dir][cli]") {
  // The library reads no environment: the program does, and says how it found the folder.
  const auto real = test::makehuman().location().path;
  ::setenv("BODYSPACE_MAKEHUMAN_DATA", real.c_str(), 1);
  const auto found = test::run_cli("template info");
  ::setenv("BODYSPACE_MAKEHUMAN_DATA", "/nonexistent/makehuman", 1);
  const auto missing = test::run_cli("template info");
  ::unsetenv("BODYSPACE_MAKEHUMAN_DATA");
  CHECK(found.code == 0);
  CHECK_THAT(found.output, Contains(real.string()) && Contains("$BODYSPACE_MAKEHUMAN_DATA"));
  CHECK(missing.code != 0);
  CHECK_THAT(missing.output, Contains("/nonexistent/makehuman") && Contains("$BODYSPACE_MAKEHUMAN_DATA"));
  // Found by name, the folder is used alone: no silent fall back on the default.
  CHECK_THAT(missing.output, !Contains("(default)"));
}

TEST_CASE("a broken MakeHuman folder names the file at fault", "[body][template][errors]") {
  test::TempDir dir;
  test::write_text(dir / "base.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\ng body\nf 1 2 9\n");
  CHECK_THROWS_WITH(body::MakeHuman(body::find_makehuman_data(dir.path())), Contains("base.obj:5"));
  test::write_text(dir / "base.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\ng helper\nf 1 2 3\n");
  CHECK_THROWS_WITH(body::MakeHuman(body::find_makehuman_data(dir.path())), Contains("no group named 'body'"));
}
