// bodyspace calibrate: biases recovered from a reference of known offsets, judged on held-out
// people before and after, stored with provenance and applied by calibrated_bodies (to
// measurements stored later too); bad reference files refused by file and line with nothing
// stored.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <sstream>

#include <nlohmann/json.hpp>

#include "helpers.h"
#include "store/database.h"

using namespace bodyspace;
using Catch::Matchers::Contains;

namespace {
struct Stored {
  std::string subject;
  double stature, waist, arm, hip;
};
std::vector<Stored> stored_people(const std::string& db_path) {
  const store::Connection db = store::open_database(db_path, false);
  store::Statement st = db.prepare("SELECT subject, stature_m, waist_girth_m, upper_arm_girth_m, hip_girth_m FROM bodies ORDER BY subject");
  std::vector<Stored> out;
  while (st.step()) out.push_back({st.text(0), st.real(1), st.real(2), st.real(3), st.real(4)});
  return out;
}
}  // namespace

TEST_CASE("bodyspace calibrate: known biases recovered, judged on held-out people, applied by calibrated_bodies", "[cli][anthropometry][iso]") {
  test::TempDir dir;
  const std::string pop = (dir / "pop").string(), db = (dir / "c.bodydb").string();
  REQUIRE(test::run_cli("-q makehuman -n 36 --seed 31 --no-table -o " + pop).code == 0);
  REQUIRE(test::run_cli("-q import " + db + " --create --manifest " + pop + "/manifest.csv").code == 0);
  const std::vector<Stored> people = stored_people(db);
  REQUIRE(people.size() == 36);
  // The reference: the stored values less a known bias (the stored stature 1 mm tall, the
  // waist 12 mm wide, the upper arm 5 mm narrow), with the reference's own noise; in three units.
  std::mt19937 rng(4);
  std::normal_distribution<double> noise(0, 1);
  std::ostringstream ref;
  // The hip's reference agrees with the stored girths but for its noise: no bias to apply.
  ref << "subject,stature_mm,waist_cm,upper_arm_girth_m,hip_mm\n";
  for (const Stored& p : people)
    ref << p.subject << "," << 1000 * (p.stature - 0.001) + 1.5 * noise(rng) << "," << 100 * (p.waist - 0.012) + 0.2 * noise(rng) << ","
        << p.arm + 0.005 + 0.001 * noise(rng) << "," << 1000 * p.hip + 1.0 * noise(rng) << "\n";
  test::write_text(dir / "ref.csv", ref.str());
  const std::string reference = (dir / "ref.csv").string();

  const auto run = test::run_cli("calibrate " + db + " --reference " + reference + " --json");
  INFO(run.output);
  REQUIRE(run.code == 0);
  const auto report = nlohmann::json::parse(run.output);
  CHECK(report["people"] == 36);
  CHECK(report["held_out_people"] == 11);  // 30 % of 36
  CHECK(report["calibration_people"] == 25);
  std::map<std::string, nlohmann::json> by_name;
  for (const auto& m : report["measurements"]) by_name[m["measurement"]] = m;
  REQUIRE(by_name.size() == 4);
  // A bias whose interval includes zero is reported, not applied (taking it off adds its error).
  CHECK(by_name["hip_girth"]["applied"] == false);
  CHECK(std::abs(by_name["hip_girth"]["bias_m"].get<double>()) <= by_name["hip_girth"]["calibration"]["ci95_half_m"].get<double>());
  // Each bias within its 95 % interval of the truth, the interval near t sd / sqrt(25).
  const std::map<std::string, double> truth = {{"stature", 0.001}, {"waist_girth", 0.012}, {"upper_arm_girth", -0.005}};
  for (const auto& [name, bias] : truth) {
    const auto& m = by_name.at(name);
    INFO(name);
    CHECK(std::abs(m["bias_m"].get<double>() - bias) <= m["calibration"]["ci95_half_m"].get<double>() * 1.5);
    CHECK(m["calibration"]["people"] == 25);
    CHECK(m["held_out_after"]["within"] == true);
    CHECK(m["applied"] == true);
  }
  // ISO 20685-1: the waist's 12 mm fails its 9 mm allowance before calibration and passes after;
  // the upper arm's 5 mm fails its 4 mm.
  CHECK(by_name["waist_girth"]["held_out_before"]["within"] == false);
  CHECK(by_name["upper_arm_girth"]["held_out_before"]["within"] == false);
  CHECK(std::abs(by_name["waist_girth"]["held_out_after"]["mean_m"].get<double>()) < 0.0015);
  CHECK(by_name["waist_girth"]["allowance_m"] == 0.009);

  // calibrated_bodies: every stored measurement less the bias in force, the uncalibrated ones as stored.
  const std::string waist_bias = "(SELECT bias_m FROM measurement_calibrations WHERE measurement = 'waist_girth_m')";
  CHECK(std::stod(test::scalar_text(db, "SELECT bias_m FROM measurement_calibrations WHERE measurement = 'waist_girth_m'")) ==
        Approx(by_name["waist_girth"]["bias_m"].get<double>()));
  CHECK(std::stod(test::scalar_text(db, "SELECT max(abs(b.waist_girth_m - c.waist_girth_m - " + waist_bias +
                                            ")) FROM bodies b JOIN calibrated_bodies c USING (subject_id)")) < 1e-12);
  CHECK(test::scalar_text(db, "SELECT count(*) FROM bodies b JOIN calibrated_bodies c USING (subject_id) WHERE b.hip_girth_m = c.hip_girth_m") == "36");
  // Provenance, and the table a person reads.
  CHECK(test::scalar_text(db, "SELECT reference_path FROM calibrations") == std::filesystem::absolute(reference).lexically_normal().string());
  const auto show = test::run_cli("calibrate " + db + " --show");
  CHECK_THAT(show.output, Contains("from 25 people of") && Contains("waist_girth_m") && Contains("11 more held out"));
  const auto table = test::run_cli("calibrate " + db + " --reference " + reference + " --dry-run");
  CHECK_THAT(table.output, Contains("ISO 20685-1 on the held-out people: 2 of 4 within before calibration, 4 of 4 after") &&
                               Contains("a dry run: nothing stored"));
  CHECK(test::scalar_text(db, "SELECT count(*) FROM calibrations") == "1");

  // Bad reference files: refused by file, line and column; nothing stored.
  auto refused = [&](const std::string& text, const std::string& says) {
    test::write_text(dir / "bad.csv", text);
    const auto r = test::run_cli("calibrate " + db + " --reference " + (dir / "bad.csv").string());
    INFO(text);
    CHECK(r.code != 0);
    CHECK_THAT(r.output, Contains(says));
  };
  const std::string a = people[0].subject, b = people[1].subject;
  refused("subject,shoe_size_mm\n" + a + ",270\n", "bad.csv:1: column 2: no measurement named 'shoe_size'");
  refused("subject,waist\n" + a + ",0.8\n", "bad.csv:1: column 2 ('waist') gives no unit");
  refused("name,waist_m\n" + a + ",0.8\n", "bad.csv:1: the header's first column must be 'subject'");
  refused("subject,waist_m,waist_girth_cm\n", "gives waist_girth a second time");
  refused("subject,waist_m\n" + a + ",0.8\nnobody-7,0.8\n", "bad.csv:3: 1 of the reference's subjects is not in");
  refused("subject,waist_m\n" + a + ",0.8\n" + a + ",0.81\n", "bad.csv:3: subject '" + a + "' is given a second time (first on line 2)");
  refused("subject,waist_m\n" + a + ",eighty\n", "bad.csv:2: waist_m is not a number");
  refused("subject,waist_m\n" + a + ",812\n", "bad.csv:2: waist_m is not a body's waist_girth in metres");
  refused("subject,waist_m\n" + a + ",0.8,0.9\n", "bad.csv:2: 3 fields, the header has 2");
  refused("subject,waist_m\n" + a + ",0.8\n" + b + ",0.8\n", "waist_girth is known both ways for 1 of the people");
  refused("", "bad.csv: empty");
  // A column in another unit than its name says, told by the stored values (cm labelled mm).
  {
    std::ostringstream cm;
    cm << "subject,stature_mm\n";
    for (const Stored& p : people) cm << p.subject << "," << 100 * p.stature << "\n";
    refused(cm.str(), "bad.csv:2: column 2 (stature_mm) is less than half the stored stature of subject '" + a + "'");
  }
  CHECK_THAT(test::run_cli("calibrate " + db + " --clear --dry-run").output, Contains("choose one"));
  CHECK_THAT(test::run_cli("calibrate " + db + " --reference " + reference + " --dry-run --hold-out 0.02").output,
             Contains("ISO 20685-1: no measurement has 2 held-out people to judge"));
  // A spreadsheet's byte order mark and CRLF lines are read past (the subjects are still unknown here).
  refused("\xEF\xBB\xBFsubject,waist_m\r\nnobody-7,0.8\r\n", "bad.csv:2: 1 of the reference's subjects is not in");
  CHECK(test::scalar_text(db, "SELECT count(*) FROM calibrations") == "1");
  CHECK(test::scalar_text(db, "SELECT count(*) FROM measurement_calibrations") == "3");

  // Measurements stored later are calibrated too; --clear stops calibrating.
  REQUIRE(test::run_cli("-q makehuman -n 2 --seed 77 --no-table -o " + (dir / "more").string()).code == 0);
  REQUIRE(test::run_cli("-q import " + db + " --manifest " + (dir / "more").string() + "/manifest.csv").code == 0);
  CHECK(test::scalar_text(db, "SELECT count(*) FROM bodies b JOIN calibrated_bodies c USING (subject_id) WHERE abs(b.waist_girth_m - c.waist_girth_m - " +
                                  waist_bias + ") < 1e-12") == "38");
  // The sizing table of the calibrated measurements: every waist less its bias, so its maximum too.
  const auto sized = test::run_cli("sizes " + db + " --calibrated --only waist --json --percentiles 100 --bands 0,120");
  REQUIRE(sized.code == 0);
  double largest = 0;
  for (const auto& r : nlohmann::json::parse(sized.output)) largest = std::max(largest, r["p100"].get<double>());
  CHECK(largest == Approx(std::stod(test::scalar_text(db, "SELECT max(waist_girth_m) - " + waist_bias + " FROM bodies"))));
  CHECK_THAT(test::run_cli("sizes " + db + " --calibrated --model m").output, Contains("give one of --calibrated and --model"));
  CHECK_THAT(test::run_cli("calibrate " + db + " --clear").output, Contains("cleared the calibration of 3 measurements"));
  CHECK(test::scalar_text(db, "SELECT count(*) FROM bodies b JOIN calibrated_bodies c USING (subject_id) WHERE b.waist_girth_m = c.waist_girth_m") == "38");
  CHECK_THAT(test::run_cli("calibrate " + db).output, Contains("give one of --reference FILE, --show and --clear"));
  CHECK(test::run_cli("calibrate " + db + " --show --json").output == "null\n");
}
