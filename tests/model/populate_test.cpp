// bodyspace populate: synthesized people from a model into the database, seeded, resumable,
// optionally with the demographics of a CSV; and the models that are built from them.
#include <catch2/catch.hpp>

#include "common/file_util.h"
#include "helpers.h"
#include "store/database.h"

using namespace bodyspace;
using Catch::Matchers::Contains;

TEST_CASE("populate: seeded synthesized people, marked, resumable without duplicates, from a CSV of demographics", "[model][populate][cli][data]") {
  test::TempDir dir;
  const std::string pop = (dir / "pop").string(), a = (dir / "a.bodydb").string(), b = (dir / "b.bodydb").string();
  REQUIRE(test::run_cli("-q makehuman -n 16 --seed 8 --no-table -o " + pop).code == 0);
  for (const std::string& db : {a, b}) {
    REQUIRE(test::run_cli("-q import " + db + " --create --manifest " + pop + "/manifest.csv").code == 0);
    REQUIRE(test::run_cli("-q model build " + db + " women -k 6 --where \"sex = 'F'\" --features height_m,weight").code == 0);
    REQUIRE(test::run_cli("-q model build " + db + " everyone -k 6").code == 0);
  }
  const auto made = test::run_cli("-q populate " + a + " --model women --count 120 --seed 5");
  REQUIRE(made.code == 0);
  CHECK_THAT(made.output, Contains("populated 120 people from model 'women' (women-s5-000001 to women-s5-000120)"));
  // Marked as synthesized, women (the members are), with the measured stature and weight.
  CHECK(test::scalar_text(a, "SELECT count(*) FROM bodies WHERE json_extract(attributes, '$.synthesized.model') = 'women' AND sex = 'F' "
                  "AND method = 'synthesized' AND height_m BETWEEN 1.3 AND 2.0 AND weight_kg BETWEEN 30 AND 150") == "120");
  CHECK(test::scalar_text(a, "SELECT count(DISTINCT round(height_m, 4)) > 100 FROM bodies WHERE method = 'synthesized'") == "1");
  // Their poses are the rest pose (the model's bodies are unposed): a model of them estimates none.
  CHECK(test::scalar_text(a, "SELECT count(*) FROM fit_poses p JOIN fits f ON f.id = p.fit_id WHERE f.method = 'synthesized' AND max_angle_deg = 0") == "120");
  const auto again = test::run_cli("populate " + a + " --model women --count 120 --seed 5");
  CHECK(again.code == 2);
  CHECK_THAT(again.output, Contains("120 of these people exist already"));
  // A run stopped after 40 and resumed makes the same people, byte for byte, and no duplicates.
  REQUIRE(test::run_cli("-q populate " + b + " --model women --count 40 --seed 5").code == 0);
  const auto resumed = test::run_cli("-q populate " + b + " --model women --count 120 --seed 5 --resume");
  REQUIRE(resumed.code == 0);
  CHECK_THAT(resumed.output, Contains("populated 80 people") && Contains("skipped 40 already there"));
  const std::string blobs = "SELECT group_concat(hex(substr(f.positions, 1, 64)) || s.external_id, ',') FROM subjects s JOIN fits f "
                            "ON f.subject_id = s.id WHERE f.method = 'synthesized' ORDER BY s.external_id";
  CHECK(test::scalar_text(a, blobs) == test::scalar_text(b, blobs));
  CHECK(test::scalar_text(b, "SELECT count(*) FROM subjects WHERE external_id LIKE 'women-s5-%'") == "120");
  // A mixed-sex model needs the people's sex.
  const auto mixed = test::run_cli("populate " + a + " --model everyone --count 5");
  CHECK(mixed.code == 2);
  CHECK_THAT(mixed.output, Contains("members of both sexes") && Contains("--sex"));
  CHECK(test::run_cli("-q populate " + a + " --model everyone --count 5 --sex M").code == 0);
  // A sizing survey of a given population: one person a row, conditioned on the model's
  // features (height_m and the cube root of weight) at the row's values.
  test::write_text(dir / "survey.csv",
                   "height_m,weight_kg,age_years,site\n1.55,52,31,north\n1.62,60,45,north\n1.70,68,29,south\n1.76,80,52,south\n");
  const auto survey = test::run_cli("-q populate " + a + " --model women --features " + (dir / "survey.csv").string() + " --prefix survey-");
  REQUIRE(survey.code == 0);
  CHECK_THAT(survey.output, Contains("populated 4 people") && Contains("survey-000001 to survey-000004"));
  CHECK(test::scalar_text(a, "SELECT group_concat(height_m || '/' || age_years || '/' || json_extract(attributes, '$.site'), ' ') FROM "
                  "(SELECT * FROM subjects WHERE external_id LIKE 'survey-%' ORDER BY external_id)") ==
        "1.55/31.0/north 1.62/45.0/north 1.7/29.0/south 1.76/52.0/south");
  // Their bodies stand as tall as asked, within what people of one height and weight vary by.
  const auto tall = test::run_cli("query " + a + " \"SELECT max(abs(stature(mesh) - height_m)) < 0.03 AS close FROM bodies WHERE subject LIKE 'survey-%'\" --format csv");
  CHECK_THAT(tall.output, Contains("close\n1"));
  // Bad rows name the file and line.
  test::write_text(dir / "bad.csv", "height_m,weight_kg\n1.6,55\n1.7\n");
  const auto bad = test::run_cli("populate " + a + " --model women --features " + (dir / "bad.csv").string() + " --prefix bad-");
  CHECK(bad.code != 0);
  CHECK_THAT(bad.output, Contains("bad.csv:3: 1 fields where the header has 2"));
  test::write_text(dir / "nofeature.csv", "age_years\n40\n");
  const auto unfit = test::run_cli("populate " + a + " --model women --features " + (dir / "nofeature.csv").string() + " --prefix x-");
  CHECK(unfit.code == 2);
  CHECK_THAT(unfit.output, Contains("cannot give them") && Contains("height_m"));
  CHECK(test::scalar_text(a, "SELECT count(*) FROM subjects WHERE external_id LIKE 'bad-%' OR external_id LIKE 'x-%'") == "0");
  // A model built from the synthesized people: their rest poses are stored, so none is estimated.
  const auto built = test::run_cli("model build " + a + " synthetic -k 5 --where \"method = 'synthesized'\" --features '' --pca randomized");
  REQUIRE(built.code == 0);
  CHECK_THAT(built.output, Contains("5 components of 129 bodies") && Contains("PCA: randomized"));
  CHECK_THAT(built.output, !Contains("estimated and stored the poses"));
}
