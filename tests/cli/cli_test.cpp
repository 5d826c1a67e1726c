#include <catch2/catch.hpp>

#include "common/file_util.h"
#include "common/version.h"
#include "helpers.h"
#include "mesh/ply_io.h"

using namespace bodyspace;
using Catch::Matchers::Contains;

TEST_CASE("bodyspace --version and --help", "[cli]") {
  const auto v = test::run_cli("--version");
  CHECK(v.code == 0);
  CHECK_THAT(v.output, Contains(std::string(version())));
  const auto h = test::run_cli("--help");
  CHECK(h.code == 0);
  CHECK_THAT(h.output, Contains("makehuman") && Contains("template") && Contains("mesh"));
  const auto none = test::run_cli("");
  CHECK(none.code == 2);
}

TEST_CASE("bodyspace template info reports the template", "[cli][data]") {
  const auto r = test::run_cli("template info");
  CHECK(r.code == 0);
  CHECK_THAT(r.output, Contains("13380") && Contains("26756") && Contains("landmarks"));
  const auto j = test::run_cli("template info --json");
  CHECK(j.code == 0);
  CHECK_THAT(j.output, Contains("\"vertices\": 13380"));
}

TEST_CASE("bad input reaches the user as a one-line error and a non-zero exit", "[cli][errors]") {
  test::TempDir dir;
  test::write_text(dir / "bad.ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n");
  const auto r = test::run_cli("mesh info " + (dir / "bad.ply").string());
  CHECK(r.code == 1);
  CHECK_THAT(r.output, Contains("bodyspace: error: ") && Contains("bad.ply") && Contains("vertex 1"));
  const auto missing = test::run_cli("--data /nonexistent template info");
  CHECK(missing.code == 2);
  CHECK_THAT(missing.output, Contains("/nonexistent"));
  const auto nodata = test::run_cli("--data " + dir.path().string() + " template info");
  CHECK(nodata.code == 1);
  CHECK_THAT(nodata.output, Contains("MakeHuman data folder not found"));
  const auto badopt = test::run_cli("makehuman --count 0 --out " + (dir / "p").string());
  CHECK(badopt.code == 2);
  CHECK_THAT(badopt.output, Contains("--count"));
}

TEST_CASE("bodyspace makehuman writes a population and prints its table", "[cli][data]") {
  test::TempDir dir;
  const auto r = test::run_cli("makehuman --count 3 --seed 5 --sex F --out " + (dir / "pop").string());
  CHECK(r.code == 0);
  CHECK_THAT(r.output, Contains("mh5_0001") && Contains("height_median"));
  CHECK(std::filesystem::exists(dir / "pop/bodies/mh5_0003.ply"));
  CHECK(std::filesystem::exists(dir / "pop/demographics.csv"));
}

TEST_CASE("bodyspace mesh convert and decimate", "[cli]") {
  test::TempDir dir;
  mesh::write_ply(test::icosphere(3), dir / "s.ply");
  CHECK(test::run_cli("mesh convert " + (dir / "s.ply").string() + " " + (dir / "s.obj").string()).code == 0);
  CHECK(test::run_cli("mesh convert " + (dir / "s.obj").string() + " " + (dir / "a.ply").string() + " --ascii").code == 0);
  CHECK(read_file(dir / "a.ply").find("format ascii") != std::string::npos);
  const auto d = test::run_cli("mesh decimate " + (dir / "s.ply").string() + " " + (dir / "c.ply").string() + " --vertices 100");
  CHECK(d.code == 0);
  CHECK(mesh::read_ply(dir / "c.ply").vertex_count() <= 100);
  const auto bad = test::run_cli("mesh convert " + (dir / "s.ply").string() + " " + (dir / "s.stl").string());
  CHECK(bad.code == 2);
  CHECK_THAT(bad.output, Contains("s.stl"));
}
