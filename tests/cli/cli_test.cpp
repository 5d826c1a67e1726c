#include <catch2/catch.hpp>

#include <cstdlib>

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
  test::write_text(dir / "bad.ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n1.5 2.5\n");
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
  // A scan larger than bodyspace reads is refused at its header, saying the limit.
  mesh::write_ply(test::icosphere(4), dir / "scan.ply");
  test::write_text(dir / "markers.csv", "name,x,y,z\nsellion,0,0.6,0.1\n");
  setenv("BODYSPACE_MAX_TRIANGLES", "1000", 1);
  const auto big = test::run_cli("fit --scan " + (dir / "scan.ply").string() + " --markers " + (dir / "markers.csv").string() +
                                 " --out " + (dir / "fit.ply").string());
  unsetenv("BODYSPACE_MAX_TRIANGLES");
  CHECK(big.code == 1);
  CHECK_THAT(big.output, Contains("scan.ply") && Contains("5120 triangles, more than bodyspace reads (1000; raise BODYSPACE_MAX_TRIANGLES"));
  CHECK_FALSE(std::filesystem::exists(dir / "fit.ply"));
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

TEST_CASE("bodyspace scan-sim scans a body and a population folder", "[cli][scan][data]") {
  test::TempDir dir;
  const auto pop = test::run_cli("makehuman --count 2 --seed 3 --no-table --out " + (dir / "pop").string());
  REQUIRE(pop.code == 0);
  const auto one = test::run_cli("scan-sim " + (dir / "pop/bodies/mh3_0001.ply").string() + " --out " + (dir / "one").string() +
                                 " --seed 4 --drop-markers 3 --voxel-mm 6");
  CHECK(one.code == 0);
  CHECK_THAT(one.output, Contains("mh3_0001"));
  for (const char* f : {"scan.ply", "markers.csv", "meta.json"}) CHECK(std::filesystem::exists(dir / "one" / f));
  CHECK_THAT(read_file(dir / "one/meta.json"), Contains("\"drop_markers\": 3") && Contains("\"soles\""));
  const auto scan = mesh::read_ply(dir / "one/scan.ply");
  CHECK(scan.has_confidence());
  CHECK(scan.has_colors());
  const auto all = test::run_cli("-q scan-sim " + (dir / "pop").string() + " --out " + (dir / "all").string() + " --voxel-mm 8");
  CHECK(all.code == 0);
  CHECK(std::filesystem::exists(dir / "all/mh3_0002/scan.ply"));
}

TEST_CASE("bodyspace scan-sim refuses bodies and options it cannot use", "[cli][scan][errors]") {
  test::TempDir dir;
  mesh::write_ply(test::unit_cube(), dir / "cube.ply");
  const auto cube = test::run_cli("scan-sim " + (dir / "cube.ply").string() + " --out " + (dir / "s").string());
  CHECK(cube.code == 1);
  CHECK_THAT(cube.output, Contains("cube.ply") && Contains("not in template topology"));
  const auto body = test::run_cli("template export " + (dir / "t.ply").string());
  REQUIRE(body.code == 0);
  const auto noise = test::run_cli("scan-sim " + (dir / "t.ply").string() + " --out " + (dir / "s").string() + " --noise-mm 50");
  CHECK(noise.code == 2);
  CHECK_THAT(noise.output, Contains("--noise-mm"));
  test::write_text(dir / "bad.png", "nope");
  const auto tex = test::run_cli("scan-sim " + (dir / "t.ply").string() + " --out " + (dir / "s").string() + " --texture " +
                                 (dir / "bad.png").string());
  CHECK(tex.code == 1);
  CHECK_THAT(tex.output, Contains("bad.png"));
  CHECK_FALSE(std::filesystem::exists(dir / "s/scan.ply"));
  std::filesystem::create_directories(dir / "empty");
  const auto folder = test::run_cli("scan-sim " + (dir / "empty").string() + " --out " + (dir / "s").string());
  CHECK(folder.code == 1);
  CHECK_THAT(folder.output, Contains("empty") && Contains("bodies/"));
}

TEST_CASE("bodyspace score reports the error of a body against its truth", "[cli][score][data]") {
  test::TempDir dir;
  REQUIRE(test::run_cli("template export " + (dir / "t.ply").string()).code == 0);
  REQUIRE(test::run_cli("scan-sim " + (dir / "t.ply").string() + " --voxel-mm 8 --out " + (dir / "s").string()).code == 0);
  const auto self = test::run_cli("score " + (dir / "t.ply").string() + " " + (dir / "t.ply").string() + " --scan " +
                                  (dir / "s/scan.ply").string() + " --json");
  CHECK(self.code == 0);
  CHECK_THAT(self.output, Contains("\"all vertices\"") && Contains("\"max_mm\": 0.0"));
  mesh::write_ply(test::unit_cube(), dir / "cube.ply");
  const auto bad = test::run_cli("score " + (dir / "cube.ply").string() + " " + (dir / "t.ply").string() + " --scan " +
                                 (dir / "s/scan.ply").string());
  CHECK(bad.code == 1);
  CHECK_THAT(bad.output, Contains("cube.ply") && Contains("template topology"));
}

TEST_CASE("bodyspace fit fits a scan and reports its stages", "[cli][fit][data]") {
  test::TempDir dir;
  REQUIRE(test::run_cli("template export " + (dir / "t.ply").string()).code == 0);
  REQUIRE(test::run_cli("scan-sim " + (dir / "t.ply").string() + " --voxel-mm 8 --out " + (dir / "s").string()).code == 0);
  const auto fit = test::run_cli("fit --scan " + (dir / "s/scan.ply").string() + " --markers " + (dir / "s/markers.csv").string() +
                                 " --out " + (dir / "f.ply").string() + " --report " + (dir / "r.json").string());
  CHECK(fit.code == 0);
  CHECK_THAT(fit.output, Contains("filled from the template"));
  const auto fitted = mesh::read_ply(dir / "f.ply");
  CHECK(fitted.vertex_count() == 13380);
  CHECK(fitted.has_confidence());  // the final data weights
  CHECK_THAT(read_file(dir / "r.json"), Contains("\"stages\"") && Contains("\"factorize_s\""));
  // A marker the landmarks do not know is an error that names it.
  test::write_text(dir / "m.csv", read_file(dir / "s/markers.csv") + "wingtip,0,0,0\n");
  const auto bad = test::run_cli("fit --scan " + (dir / "s/scan.ply").string() + " --markers " + (dir / "m.csv").string() +
                                 " --out " + (dir / "g.ply").string());
  CHECK(bad.code == 1);
  CHECK_THAT(bad.output, Contains("wingtip"));
  CHECK_FALSE(std::filesystem::exists(dir / "g.ply"));
  const auto nomarkers = test::run_cli("fit --scan " + (dir / "s/scan.ply").string() + " --out " + (dir / "g.ply").string());
  CHECK(nomarkers.code == 2);
  CHECK_THAT(nomarkers.output, Contains("--markers"));
}
