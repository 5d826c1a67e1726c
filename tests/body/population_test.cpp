#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>

#include "body/population.h"
#include "common/errors.h"
#include "common/file_util.h"
#include "helpers.h"
#include "mesh/ply_io.h"

using namespace bodyspace;
using Catch::Matchers::Contains;

namespace {
std::map<std::string, std::string> all_files(const std::filesystem::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out[std::filesystem::relative(e.path(), dir).string()] = read_file(e.path());
  return out;
}
}  // namespace

TEST_CASE("the same seed gives the same bytes, whatever the thread count", "[body][population][data]") {
  test::TempDir a, b, c;
  body::PopulationOptions o;
  o.count = 5;
  o.seed = 42;
  o.pose_deg = 8;
  o.threads = 1;
  body::generate_population(test::makehuman(), o, a.path());
  o.threads = 2;
  body::generate_population(test::makehuman(), o, b.path());
  const auto fa = all_files(a.path()), fb = all_files(b.path());
  REQUIRE(fa.size() == 5 + 3);  // bodies, demographics.csv, manifest.csv, population.json
  CHECK(fa == fb);
  o.seed = 43;
  body::generate_population(test::makehuman(), o, c.path());
  CHECK(all_files(c.path()).at("demographics.csv") != fa.at("demographics.csv"));
}

TEST_CASE("a generated population has plausible adult statures and weights", "[body][population][data]") {
  test::TempDir dir;
  body::PopulationOptions o;
  o.count = 40;
  o.seed = 7;
  const auto people = body::generate_population(test::makehuman(), o, dir.path());
  REQUIRE(people.size() == 40);
  int females = 0;
  for (const auto& p : people) {
    INFO(p.id);
    females += p.sex == 'F';
    CHECK(p.age_years >= 18);
    CHECK(p.age_years <= 80);
    CHECK(p.measured.stature_m > (p.sex == 'F' ? 1.40 : 1.50));
    CHECK(p.measured.stature_m < (p.sex == 'F' ? 1.90 : 2.05));
    CHECK(p.measured.mosteller_weight_kg > 38);
    CHECK(p.measured.mosteller_weight_kg < 140);
    // The stature asked for is met (MakeHuman's height targets are linear per side).
    CHECK(p.measured.stature_m == Approx(p.target_stature_m).margin(0.02));
    // Volume (density about that of water) and Mosteller agree roughly on the mass.
    CHECK(p.measured.volume_m3 * 1000.0 == Approx(p.measured.mosteller_weight_kg).epsilon(0.2));
  }
  CHECK(females > 8);
  CHECK(females < 32);
  const auto summary = body::summarise(people);
  REQUIRE(summary.size() == 2);
  CHECK(summary[1].stature_median > summary[0].stature_median);  // men are taller on average

  // Every body is in template topology.
  const auto m = mesh::read_ply(dir / ("bodies/" + people[3].id + ".ply"));
  CHECK(m.vertex_count() == 13380);
  CHECK(m.triangles == test::makehuman().body_template().mesh.triangles);
  // The CSV has a header and one row per person, with every weight used.
  std::istringstream csv(read_file(dir / "demographics.csv"));
  std::string header;
  std::getline(csv, header);
  CHECK_THAT(header, Contains("id,sex,age_years,height_m,weight_kg,african,asian,caucasian,gender,age,muscle,weight,height,proportions"));
  CHECK_THAT(header, Contains("measure-waist-circ"));
  int rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  CHECK(rows == 40);
}

TEST_CASE("sex and age options are honoured", "[body][population][data]") {
  test::TempDir dir;
  body::PopulationOptions o;
  o.count = 6;
  o.sex = body::SexChoice::male;
  o.age_min = 60;
  o.age_max = 70;
  for (const auto& p : body::generate_population(test::makehuman(), o, dir.path())) {
    CHECK(p.sex == 'M');
    CHECK(p.macro.gender > 0.7);
    CHECK(p.age_years >= 60);
    CHECK(p.age_years <= 70);
  }
}

TEST_CASE("pose changes move the body but not its measured stature", "[body][population][data]") {
  body::PopulationOptions rest, posed;
  posed.pose_deg = 10;
  body::Person a = body::draw_person(rest, 0), b = body::draw_person(posed, 0);
  CHECK(a.sex == b.sex);
  CHECK(a.age_years == b.age_years);
  const auto pa = body::realise_person(test::makehuman(), a);
  const auto pb = body::realise_person(test::makehuman(), b);
  CHECK(a.measured.stature_m == b.measured.stature_m);
  const double moved = (pa - pb).rowwise().norm().maxCoeff();
  CHECK(moved > 0.01);
  CHECK(moved < 0.5);
}

TEST_CASE("bad population options are refused by name", "[body][population][errors]") {
  body::PopulationOptions o;
  o.count = 0;
  CHECK_THROWS_WITH(o.validate(), Contains("--count"));
  o.count = 3;
  o.age_min = 10;
  CHECK_THROWS_WITH(o.validate(), Contains("--age"));
  o.age_min = 30;
  o.age_max = 20;
  CHECK_THROWS_WITH(o.validate(), Contains("--age"));
  o.age_max = 40;
  o.pose_deg = 90;
  CHECK_THROWS_WITH(o.validate(), Contains("--pose-deg"));
  test::TempDir dir;
  test::write_text(dir / "file", "x");
  o.pose_deg = 0;
  CHECK_THROWS_WITH(body::generate_population(test::makehuman(), o, dir / "file"), Contains("not a directory"));
}
