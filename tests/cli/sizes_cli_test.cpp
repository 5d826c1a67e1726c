// bodyspace sizes: percentiles of the measurement set by sex and age band, from the stored
// columns or of a synthesized population, as a table, CSV, JSON and a chart; bad bands,
// percentiles and names refused.
#include <catch2/catch.hpp>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "anthropometry/definitions.h"
#include "helpers.h"

using namespace bodyspace;
using Catch::Matchers::Contains;

TEST_CASE("bodyspace sizes: percentiles by sex and age band, of a database and of a synthesized population", "[cli][data][anthropometry]") {
  test::TempDir dir;
  const std::string pop = (dir / "pop").string(), db = (dir / "s.bodydb").string();
  REQUIRE(test::run_cli("-q makehuman -n 12 --seed 14 --no-table -o " + pop).code == 0);
  REQUIRE(test::run_cli("-q import " + db + " --create --manifest " + pop + "/manifest.csv").code == 0);
  const auto table = test::run_cli("sizes " + db + " --only stature,waist --bands 18,50,80");
  REQUIRE(table.code == 0);
  CHECK_THAT(table.output, Contains("p5 (cm)") && Contains("waist_girth") && Contains("F    18-50") && Contains("M    50-80"));
  // JSON: a row a measurement a group; the median of the stored statures is the table's.
  const auto json = test::run_cli("sizes " + db + " --json --percentiles 0,50,100 --bands 18,80");
  REQUIRE(json.code == 0);
  const auto rows = nlohmann::json::parse(json.output);
  CHECK(rows.size() == 2 * anthropometry::default_definitions().size());
  std::int64_t people = 0;
  for (const auto& r : rows) {
    if (r["measurement"] != "stature") continue;
    people += r["people"].get<std::int64_t>();
    CHECK(r["p0"].get<double>() <= r["p50"].get<double>());
    CHECK(r["p50"].get<double>() <= r["p100"].get<double>());
    const std::string sex = r["sex"];
    CHECK(r["p100"].get<double>() == Approx(std::stod(test::scalar_text(db, "SELECT max(stature_m) FROM bodies WHERE sex = '" + sex + "'"))));
  }
  CHECK(people == 12);
  // A synthesized population: each body measured.
  REQUIRE(test::run_cli("-q model build " + db + " all -k 6").code == 0);
  const auto synth = test::run_cli("sizes " + db + " --model all --count 30 --seed 2 --csv --only inside_leg --chart " + (dir / "c.png").string());
  REQUIRE(synth.code == 0);
  CHECK_THAT(synth.output, Contains("measurement,sex,age,people,p5_m,p50_m,p95_m\ncrotch_height,all,all,30,0."));
  {
    // One panel, with the population's percentile curve drawn across it (grey: no sex split).
    const Image chart = read_png(dir / "c.png");
    const test::PixelBox curve = test::pixels_near(chart, {60, 60, 60}, 4);
    INFO("chart " << chart.width() << " x " << chart.height() << ", curve " << curve.count << " px, " << curve.width() << " wide");
    CHECK(curve.count > 100);
    CHECK(curve.width() > chart.width() / 2);
  }
  // Refusals.
  CHECK_THAT(test::run_cli("sizes " + db + " --bands 30,18").output, Contains("the age bands' edges must increase (30, 18)"));
  CHECK_THAT(test::run_cli("sizes " + db + " --percentiles 50,101").output, Contains("percentile 101.0 is outside 0..100"));
  CHECK_THAT(test::run_cli("sizes " + db + " --only shoe_size").output, Contains("no measurement named 'shoe_size'"));
  CHECK_THAT(test::run_cli("sizes " + db + " --model nobody").output, Contains("no model named 'nobody'"));
}
