// bodyspace measure: the set on body files as a table, CSV or JSON, the set itself listed,
// pictures of each measurement's path, and clear refusals (unknown names, other topologies,
// files that do not read).
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "anthropometry/definitions.h"
#include "common/file_util.h"
#include "helpers.h"
#include "mesh/ply_io.h"

using namespace bodyspace;
using Catch::Matchers::Contains;

TEST_CASE("bodyspace measure: bodies as a table, CSV and JSON, the set listed, pictures drawn", "[cli][data][anthropometry]") {
  test::TempDir dir;
  test::write_drawn_body(dir.path(), "a", 41);
  test::write_drawn_body(dir.path(), "b", 42);
  const std::string a = (dir / "bodies/a.ply").string(), b = (dir / "bodies/b.ply").string();
  const auto table = test::run_cli("measure " + a + " " + b);
  REQUIRE(table.code == 0);
  CHECK_THAT(table.output, Contains("measurement (cm)") && Contains("a.ply") && Contains("b.ply") && Contains("waist_girth") &&
                               Contains("crotch_length"));
  const auto csv = test::run_cli("measure " + a + " " + b + " --csv --only waist,hip_girth,stature");
  REQUIRE(csv.code == 0);
  CHECK_THAT(csv.output, Contains("body,stature_m,waist_girth_m,hip_girth_m\n" + a + ","));
  const auto json = test::run_cli("measure " + a + " --json");
  REQUIRE(json.code == 0);
  const auto j = nlohmann::json::parse(json.output);
  REQUIRE(j.size() == 1);
  CHECK(j[0]["body"] == a);
  CHECK(j[0]["measurements"].size() == anthropometry::default_definitions().size());
  CHECK(j[0]["measurements"]["stature"].get<double>() > 1.3);
  const auto list = test::run_cli("measure --list");
  REQUIRE(list.code == 0);
  CHECK_THAT(list.output, Contains("ISO 8559-1: waist girth") && Contains("across_back") && Contains("narrowest girth"));
  const auto pictures = test::run_cli("measure " + a + " --only waist,arm_length --pictures " + (dir / "pics").string());
  REQUIRE(pictures.code == 0);
  {
    // The body drawn, and the waist's tape in red across it: a band far flatter than the body
    // is tall, at about three fifths of its height from the soles.
    const Image waist = read_png(dir / "pics/waist_girth.png");
    const test::PixelBox body = test::pixels_not(waist, waist.at(0, waist.height() - 1), 6);
    const test::PixelBox tape = test::pixels_near(waist, {200, 30, 30}, 10);
    INFO("body " << body.width() << " x " << body.height() << " px at y " << body.y0 << ".." << body.y1 << "; tape " << tape.count
                 << " px, " << tape.width() << " x " << tape.height() << " at y " << tape.y0 << ".." << tape.y1);
    CHECK(body.height() > waist.height() / 2);
    REQUIRE(tape.count > 50);
    CHECK(tape.height() < body.height() / 6);
    CHECK(tape.width() > body.width() / 5);
    const double level = static_cast<double>(body.y1 - (tape.y0 + tape.y1) / 2) / body.height();  // from the soles
    CHECK(level > 0.5);
    CHECK(level < 0.7);
  }
  CHECK(std::filesystem::exists(dir / "pics/arm_length.png"));
  CHECK_FALSE(std::filesystem::exists(dir / "pics/stature.png"));
}

TEST_CASE("bodyspace measure refuses unknown measurements, other topologies and unreadable files", "[cli][data][anthropometry]") {
  test::TempDir dir;
  test::write_drawn_body(dir.path(), "a", 43);
  const std::string a = (dir / "bodies/a.ply").string();
  const auto unknown = test::run_cli("measure " + a + " --only waist,collar");
  CHECK(unknown.code == 2);
  CHECK_THAT(unknown.output, Contains("no measurement named 'collar'"));
  const std::string cube = (dir / "cube.ply").string();
  mesh::write_ply(test::unit_cube(), cube);
  const auto other = test::run_cli("measure " + a + " " + cube);
  CHECK(other.code != 0);
  CHECK_THAT(other.output, Contains(cube + ": a mesh of another topology (8 vertices, 12 triangles)") && Contains("13380 vertices"));
  test::write_text(dir / "broken.ply", "ply\nformat ascii 1.0\nelement vertex 3\n");
  const auto broken = test::run_cli("measure " + (dir / "broken.ply").string());
  CHECK(broken.code != 0);
  CHECK_THAT(broken.output, Contains("broken.ply"));
  const auto none = test::run_cli("measure");
  CHECK(none.code == 2);
  CHECK_THAT(none.output, Contains("no bodies to measure"));
}

TEST_CASE("bodyspace measure --standard-posture: a posed person's leg heights as the same person's standing at rest, and says so",
          "[cli][data][anthropometry]") {
  test::TempDir dir;
  // The same three people (one seed), standing at rest and posed up to 15 degrees a joint.
  REQUIRE(test::run_cli("-q makehuman -n 3 --seed 12 --no-table -o " + (dir / "rest").string()).code == 0);
  REQUIRE(test::run_cli("-q makehuman -n 3 --seed 12 --pose-deg 15 --no-table -o " + (dir / "posed").string()).code == 0);
  auto measured = [&](const std::string& which, const std::string& extra) {
    std::string files;
    for (int i = 1; i <= 3; ++i) files += " " + (dir / which / "bodies" / ("mh12_000" + std::to_string(i) + ".ply")).string();
    const auto r = test::run_cli("measure" + files + " --json --only crotch_height,knee_height" + extra);
    INFO(r.output);
    REQUIRE(r.code == 0);
    return nlohmann::json::parse(r.output);
  };
  const auto rest = measured("rest", ""), posed = measured("posed", ""), standard = measured("posed", " --standard-posture");
  double off_posed = 0, off_standard = 0;
  for (int i = 0; i < 3; ++i) {
    CHECK_THAT(standard[i]["posture"].get<std::string>(), Contains("standard posture: unposed from") && Contains("to the template's stance"));
    CHECK(posed[i]["posture"] == "as given");
    for (const char* m : {"crotch_height", "knee_height"}) {
      const double truth = rest[i]["measurements"][m];
      off_posed += std::abs(posed[i]["measurements"][m].get<double>() - truth) / 6;
      off_standard += std::abs(standard[i]["measurements"][m].get<double>() - truth) / 6;
    }
  }
  INFO("mean difference from the people at rest: as posed " << 1000 * off_posed << " mm, in the standard posture " << 1000 * off_standard << " mm");
  CHECK(off_standard < 0.003);
  CHECK(off_posed > 2 * off_standard);
}
