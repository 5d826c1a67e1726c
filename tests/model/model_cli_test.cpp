#include <catch2/catch.hpp>

#include <filesystem>

#include <sstream>

#include "body/population.h"
#include "common/file_util.h"
#include "helpers.h"
#include "mesh/mesh_file.h"

using namespace bodyspace;
using Catch::Matchers::Contains;

TEST_CASE("bodyspace model: build, show, synthesize, edit, fit-markers, morph, evaluate, drop, bad input named", "[model][cli][data]") {
  test::TempDir dir;
  const std::string pop = (dir / "pop").string(), db = (dir / "m.bodydb").string();
  REQUIRE(test::run_cli("-q makehuman -n 12 --seed 4 --no-table -o " + pop).code == 0);
  // No subject has a 'site' attribute: a model on it names the rows.
  REQUIRE(test::run_cli("-q import " + db + " --create --manifest " + pop + "/manifest.csv").code == 0);
  const auto missing = test::run_cli("model build " + db + " bad --features height,site");
  CHECK(missing.code != 0);
  CHECK_THAT(missing.output, Contains("features missing for 12 row(s)") && Contains("mh4_0001 (site)"));
  const auto too_many = test::run_cli("model build " + db + " bad -k 12");
  CHECK(too_many.code == 2);
  CHECK_THAT(too_many.output, Contains("at most 11"));
  const auto one = test::run_cli("model build " + db + " bad --where \"subject = 'mh4_0001'\"");
  CHECK_THAT(one.output, Contains("at least 2 bodies"));
  const auto build = test::run_cli("model build " + db + " all -k 6");
  REQUIRE(build.code == 0);
  CHECK_THAT(build.output, Contains("6 components of 12 bodies") && Contains("feature height: R^2"));
  CHECK(test::run_cli("model build " + db + " all -k 3").code != 0);  // the name is taken
  // The CLI records how it built a model, as CREATE MODEL does (one use case, app/).
  {
    const auto opts = test::run_cli("query " + db + " \"SELECT options, selection FROM models WHERE name = 'all'\" --format csv");
    CHECK_THAT(opts.output, Contains("components") && Contains("6") && Contains("height") && Contains("all bodies"));
  }
  // --where is a condition compiled by the query engine, read-only: it cannot close the
  // statement and run another, nor write.
  const auto sneaky = test::run_cli("model build " + db + " bad --where \"1) UNION SELECT 1; DELETE FROM models; --\"");
  CHECK(sneaky.code != 0);
  const auto writes = test::run_cli("model build " + db + " bad --where \"(SELECT count(*) FROM models) >= 0 AND sqlite_version() AND load_extension('x')\"");
  CHECK(writes.code != 0);
  CHECK_THAT(writes.output, Contains("load_extension"));
  CHECK_THAT(test::run_cli("model list " + db).output, Contains("all"));  // still there
  const auto women = test::run_cli("model build " + db + " women -k 2 --where \"sex = 'F'\" --features height");
  CHECK(women.code == 0);
  CHECK(test::run_cli("model drop " + db + " women").code == 0);
  CHECK_THAT(test::run_cli("model list " + db).output, Contains("all"));
  CHECK_THAT(test::run_cli("model show " + db + " all").output, Contains("sigma_vertex_rms_mm") && Contains("PCA: exact"));
  // The randomized, streamed PCA when asked for; build and show say so.
  const auto streamed = test::run_cli("model build " + db + " streamed -k 4 --pca randomized --power-iterations 4 --seed 3");
  CHECK(streamed.code == 0);
  CHECK_THAT(streamed.output, Contains("PCA: randomized block subspace iteration") && Contains("4 power iterations, seed 3"));
  CHECK_THAT(test::run_cli("model show " + db + " streamed --json").output, Contains("\"pca\": \"randomized"));
  CHECK(test::run_cli("model build " + db + " bad --pca svd").code != 0);
  const auto synth = test::run_cli("model synthesize " + db + " all -n 3 --seed 2 --out " + (dir / "syn").string());
  CHECK(synth.code == 0);
  CHECK(mesh::read_mesh(dir / "syn" / "synth_0003.ply").vertex_count() == 13380);
  const auto tall = test::run_cli("model synthesize " + db + " all --features height=1.8,weight=75 --out " + (dir / "tall.ply").string());
  CHECK(tall.code == 0);
  const auto at = tall.output.find("stature ");
  REQUIRE(at != std::string::npos);
  CHECK(std::stod(tall.output.substr(at + 8)) == Approx(1.8).margin(0.015));
  CHECK(test::run_cli("model synthesize " + db + " all --features height=1.8 --out x.ply").code != 0);  // weight missing
  // Values that are not decimal numbers, names given twice, an empty list, a feature that is not
  // a column name, an output folder that is a file: refused before anything is made, by name.
  for (const auto& [features, says] : std::vector<std::pair<std::string, std::string>>{
           {"height=nan,weight=80", "'nan' is not a number"},
           {"height=0x10,weight=80", "'0x10' is not a number"},
           {"height=1.8,height=1.9,weight=80", "'height' is given twice"},
           {"''", "give NAME=VALUE pairs"}}) {
    const auto bad = test::run_cli("model synthesize " + db + " all --features " + features + " --out " + (dir / "bad.ply").string());
    CHECK(bad.code == 2);
    CHECK_THAT(bad.output, Contains("--features: " + says));
  }
  CHECK_FALSE(std::filesystem::exists(dir / "bad.ply"));
  const auto quoted = test::run_cli("model build " + db + " q --components 2 --features \"fit_id'--'\"");
  CHECK(quoted.code == 2);
  CHECK_THAT(quoted.output, Contains("feature 'fit_id'--'' is not a column name"));
  const auto onto_file = test::run_cli("model synthesize " + db + " all -n 2 --out " + pop + "/manifest.csv");
  CHECK(onto_file.code == 2);
  CHECK_THAT(onto_file.output, Contains("manifest.csv: exists and is not a folder"));
  CHECK(test::run_cli("model build " + db + " negative --components -3").code == 2);
  // The default 30 components of a 12-body model: the message says how many it can take, and which option asks.
  const auto too_few = test::run_cli("model evaluate " + db + " all --out " + (dir / "ev_bad.csv").string());
  CHECK(too_few.code == 2);
  CHECK_THAT(too_few.output, Contains("there are 12, so at most 10 components") && Contains("--max-components"));
  // Features that are stored measurements: the body made is measured again until it has them.
  REQUIRE(test::run_cli("-q model build " + db + " measured -k 8 --features stature_m,waist_girth_m,hip_girth_m").code == 0);
  const std::string made = (dir / "made.ply").string();
  REQUIRE(test::run_cli("model synthesize " + db + " measured --features stature_m=1.72,waist_girth_m=0.80,hip_girth_m=1.0 --out " + made).code == 0);
  {
    const std::string csv = test::run_cli("measure " + made + " --only stature,waist,hip --csv").output;
    const auto row = csv.find(made + ",");
    REQUIRE(row != std::string::npos);
    std::istringstream values(csv.substr(row + made.size() + 1));
    double stature = 0, waist = 0, hip = 0;
    char comma = 0;
    values >> stature >> comma >> waist >> comma >> hip;
    CHECK(stature == Approx(1.72).margin(0.002));
    CHECK(waist == Approx(0.80).margin(0.002));
    CHECK(hip == Approx(1.0).margin(0.002));
  }
  const auto far = test::run_cli("model synthesize " + db + " measured --features stature_m=1.72,waist_girth_m=0.3,hip_girth_m=1.0 --out x.ply");
  CHECK(far.code == 2);
  CHECK_THAT(far.output, Contains("the features: outside what model 'measured' can reach: waist_girth_m => 0.300 is") &&
                             Contains("cm below the members' least"));
  const auto edit = test::run_cli("model edit " + db + " all --subject mh4_0002 --delta height=0.05 --out " + (dir / "e.ply").string());
  CHECK(edit.code == 0);
  // Markers the template does not know.
  test::write_text(dir / "markers.csv", "name,x,y,z\nsellion,0,0.6,0.1\nnot_a_landmark,0,0,0\n");
  const auto unknown = test::run_cli("model fit-markers " + db + " all --markers " + (dir / "markers.csv").string() + " --out x.ply");
  CHECK(unknown.code != 0);
  CHECK_THAT(unknown.output, Contains("not_a_landmark"));
  CHECK(test::run_cli("model morph " + db + " --from mh4_0001 --to mh4_0002 --t 0.5 --out " + (dir / "mo.obj").string()).code == 0);
  const auto ev = test::run_cli("model evaluate " + db + " all --max-components 5 --samples 50 --out " + (dir / "ev.csv").string() +
                                " --plot " + (dir / "ev.png").string());
  CHECK(ev.code == 0);
  CHECK(read_file(dir / "ev.csv").rfind("k,compactness,generalisation_mm", 0) == 0);
  {
    // The plot's three panels side by side, each with its curve: compactness (blue),
    // generalisation (red) and specificity (green), left to right.
    const Image plot = read_png(dir / "ev.png");
    const test::PixelBox compact = test::pixels_near(plot, {30, 90, 200}, 8), general = test::pixels_near(plot, {200, 60, 40}, 8),
                         specific = test::pixels_near(plot, {40, 150, 60}, 8);
    INFO("curve pixels: compactness " << compact.count << ", generalisation " << general.count << ", specificity " << specific.count);
    CHECK(compact.count > 100);
    CHECK(general.count > 100);
    CHECK(specific.count > 100);
    CHECK(compact.x1 < general.x0);
    CHECK(general.x1 < specific.x0);
    CHECK(compact.width() > plot.width() / 6);  // a curve across its panel, not a dot
  }
  CHECK_THAT(ev.output, !Contains("even sample"));
  // A large model is evaluated on an even sample of its members, and says so.
  const auto sampled = test::run_cli("model evaluate " + db + " all --max-components 3 --samples 20 --bodies 6 --out " +
                                     (dir / "ev6.csv").string());
  CHECK(sampled.code == 0);
  CHECK_THAT(sampled.output, Contains("evaluating an even sample of 6 of the model's 12 members"));
  CHECK(read_file(dir / "ev6.csv") != read_file(dir / "ev.csv"));
  CHECK(test::run_cli("model drop " + db + " all").code == 0);
  CHECK_THAT(test::run_cli("model show " + db + " all").output, Contains("no model named 'all'"));
}
