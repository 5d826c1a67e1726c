// bodyspace db register (coregistration, issue 35): a round builds a model of each sex from the
// newest fits of the scanned subjects and refits every scan with it, storing the new fits with
// the round's record; a killed round is finished by the next run, refitting only what it had
// not; too few fits for the component count, and scans missing or changed since their fit, are
// refused with nothing stored.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "app/coregistration.h"
#include "helpers.h"
#include "mesh/mesh_file.h"
#include "store/catalogue.h"
#include "store/database.h"

using namespace bodyspace;
using Catch::Matchers::Contains;

namespace {
// Five women scanned with markers and imported (fitted from the template).
void make_scanned_women(const std::filesystem::path& dir) {
  auto must = [](const test::CliResult& r, const char* what) {
    if (r.code != 0) throw std::runtime_error(std::string("fixture: ") + what + ": " + r.output);
  };
  const std::string pop = (dir / "pop").string();
  must(test::run_cli("-q makehuman -n 5 --seed 8100 --sex F --no-table -o " + pop), "makehuman");
  must(test::run_cli("-q scan-sim " + pop + " --seed 8101 -o " + (dir / "scans").string()), "scan-sim");
  std::string manifest = "subject,sex,age_years,height_m,weight_kg,scan,markers\n";
  for (int i = 1; i <= 5; ++i) {
    const std::string s = "mh8100_000" + std::to_string(i);
    manifest += s + ",F,40,1.65,65,scans/" + s + "/scan.ply,scans/" + s + "/markers.csv\n";
  }
  test::write_text(dir / "scans.csv", manifest);
  must(test::run_cli("-q import " + (dir / "w.bodydb").string() + " --create --jobs 2 --manifest " + (dir / "scans.csv").string()), "import");
}

// A copy of the fixture whose database names the copy's scans (the import stored absolute paths).
struct ScannedWomen {
  test::TempDir dir;
  std::string db;
  ScannedWomen() {
    const std::filesystem::path cache = test::cached_fixture("scanned-women", make_scanned_women);
    std::filesystem::copy(cache, dir.path(), std::filesystem::copy_options::recursive);
    db = (dir / "w.bodydb").string();
    store::Connection c = store::open_database(db, true);
    store::Statement st = c.prepare("UPDATE scans SET source_path = replace(source_path, ?, ?)");
    st.bind(1, std::filesystem::canonical(cache).string()).bind(2, std::filesystem::canonical(dir.path()).string());
    st.run("moving the fixture's scans");
  }
  std::filesystem::path scan(int i) const { return dir / "scans" / ("mh8100_000" + std::to_string(i)) / "scan.ply"; }
  // Each subject's newest fit against their true body (mean vertex distance, m).
  double error_to_truth_m() const {
    const store::Connection c = store::open_database(db, false);
    store::CodecCache codecs(c);
    double sum = 0;
    for (int i = 1; i <= 5; ++i) {
      const std::string s = "mh8100_000" + std::to_string(i);
      const std::int64_t fit = c.scalar("SELECT fit_id FROM bodies WHERE subject = '" + s + "'");
      sum += (store::load_fit_positions(c, codecs, fit) - mesh::read_mesh(dir / "pop" / "bodies" / (s + ".ply")).positions).rowwise().norm().mean();
    }
    return sum / 5;
  }
};

app::CoregistrationOptions quiet_round(int components) {
  app::CoregistrationOptions o;
  o.rounds = 1;
  o.components = components;
  o.until_mm = 0;
  o.progress = false;
  return o;
}

std::int64_t rows_in(const store::Connection& c, const std::string& table) { return c.scalar("SELECT count(*) FROM " + table); }
}  // namespace

TEST_CASE("db register: a round refits every scanned subject with a model of the fits, stored with its record, and a killed round resumes",
          "[store][coregistration][fit][data]") {
  const ScannedWomen f;
  const double before = f.error_to_truth_m();
  {
    store::Connection c = store::open_database(f.db, true);
    const app::CoregistrationSummary s = app::coregister(c, quiet_round(3));
    REQUIRE(s.rounds.size() == 1);
    const app::RoundReport& r = s.rounds[0];
    CHECK(r.finished);
    CHECK(r.subjects == 5);
    CHECK(r.refitted_now == 5);
    REQUIRE(r.models.count('F'));
    CHECK(r.models.at('F').name == "register-r1-F");
    CHECK(r.models.at('F').members == 5);
    CHECK(r.models.at('F').generalisation_mm > 0);
    // The fits moved, but not far: the model was built from them.
    CHECK(r.movement_mean_mm > 0.05);
    CHECK(r.movement_mean_mm < 5);
    CHECK(r.area_distortion >= 1);
    CHECK(r.area_distortion < 4);
    // Every subject's body is now the round's fit, of the same scan, with its record.
    CHECK(c.scalar("SELECT count(*) FROM bodies WHERE method = 'fit:coregistration'") == 5);
    CHECK(c.scalar("SELECT count(*) FROM fits f JOIN registration_round_fits r ON r.fit_id = f.id JOIN fits p ON p.id = r.previous_fit_id "
                   "WHERE f.scan_id = p.scan_id AND r.round = 1 AND json_extract(f.metrics, '$.model') = 'register-r1-F'") == 5);
    CHECK(c.scalar("SELECT component_count FROM models WHERE name = 'register-r1-F'") == 3);
    CHECK(c.scalar("SELECT count(*) FROM registration_rounds WHERE report IS NOT NULL AND finished_at IS NOT NULL") == 1);
    // Measured, like every stored fit.
    CHECK(c.scalar("SELECT count(*) FROM bodies WHERE stature_m BETWEEN 1.3 AND 2.1") == 5);
  }
  // The model of the others pulls what one fit got wrong back; it does not push the fits off.
  const double after = f.error_to_truth_m();
  INFO("mean vertex error against the truth: imported " << 1000 * before << " mm, after a round " << 1000 * after << " mm");
  CHECK(after < before + 0.0005);

  // Killed in round 2 after three of the five refits: the next run refits the other two only.
  {
    store::Connection c = store::open_database(f.db, true);
    app::coregister(c, quiet_round(3));
    c.exec("UPDATE registration_rounds SET report = NULL, finished_at = NULL WHERE round = 2");
    c.exec("DELETE FROM fits WHERE id IN (SELECT fit_id FROM registration_round_fits WHERE round = 2 ORDER BY fit_id DESC LIMIT 2)");
    REQUIRE(rows_in(c, "fits") == 5 + 5 + 3);
    const app::CoregistrationSummary s = app::coregister(c, quiet_round(3));
    REQUIRE(s.rounds.size() == 1);
    CHECK(s.rounds[0].round == 2);
    CHECK(s.rounds[0].refitted_now == 2);
    CHECK(s.rounds[0].finished);
    CHECK(rows_in(c, "fits") == 5 + 5 + 5);
    CHECK(c.scalar("SELECT count(*) FROM registration_round_fits WHERE round = 2") == 5);
    CHECK(rows_in(c, "registration_rounds") == 2);
  }
  // Round 3 with one subject's stored markers in millimetres: that refit refused by name, the
  // others stored, the round left unfinished.
  {
    store::Connection c = store::open_database(f.db, true);
    c.exec("UPDATE scans SET markers = (SELECT json_group_array(json_object('name', json_extract(value, '$.name'), 'x', "
           "1000 * json_extract(value, '$.x'), 'y', 1000 * json_extract(value, '$.y'), 'z', 1000 * json_extract(value, '$.z'))) "
           "FROM json_each(scans.markers)) WHERE subject_id = (SELECT id FROM subjects WHERE external_id = 'mh8100_0003')");
  }
  const auto mm = test::run_cli("-q db register " + f.db + " -k 3 --rounds 1");
  INFO(mm.output);
  CHECK(mm.code == 1);
  CHECK_THAT(mm.output, Contains("round 3: subject 'mh8100_0003': ") && Contains("markers lie far outside the scan"));
  CHECK_THAT(mm.output, Contains("round 3 is unfinished (1 refits failed): rerun to finish it"));
  CHECK(test::scalar_text(f.db, "SELECT count(*) FROM registration_round_fits WHERE round = 3") == "4");
  CHECK(test::scalar_text(f.db, "SELECT report IS NULL FROM registration_rounds WHERE round = 3") == "1");
  // Its model dropped, the round cannot be finished: it says so, and how to go on.
  REQUIRE(test::run_cli("model drop " + f.db + " register-r3-F").code == 0);
  const auto gone = test::run_cli("db register " + f.db + " -k 3");
  CHECK(gone.code == 2);
  CHECK_THAT(gone.output, Contains("round 3's model 'register-r3-F' is gone") && Contains("db register --abandon"));
  const auto abandoned = test::run_cli("db register " + f.db + " --abandon");
  CHECK(abandoned.code == 0);
  CHECK_THAT(abandoned.output, Contains("round 3 abandoned with the refits it has; the next db register begins round 4"));

  const auto shown = test::run_cli("db register " + f.db + " --show");
  INFO(shown.output);
  CHECK(shown.code == 0);
  CHECK_THAT(shown.output, Contains("2 (k 3)") && Contains("finished") && Contains("4 (0)") && Contains("abandoned"));
}

TEST_CASE("db register refuses too few fits for the component count, and scans missing or changed since their fit, storing nothing, "
          "until relocate-scans finds them moved",
          "[store][coregistration][errors][data]") {
  const ScannedWomen f;
  auto nothing_stored = [&] {
    const store::Connection c = store::open_database(f.db, false);
    CHECK(rows_in(c, "registration_rounds") == 0);
    CHECK(rows_in(c, "models") == 0);
    CHECK(rows_in(c, "fits") == 5);
  };
  auto refused = [&](int components) {
    const auto r = test::run_cli("db register " + f.db + " --components " + std::to_string(components));
    CHECK(r.code != 0);
    return r.output;
  };
  CHECK_THAT(refused(10), Contains("a round's model of 10 components needs at least 12 fits of each sex; the women have 5 "
                                   "(--components 3 at most)"));
  nothing_stored();

  // One scan changed (a byte appended), another gone: both named, with their subjects.
  const std::filesystem::path kept = f.dir / "scan-2.kept";
  std::filesystem::copy_file(f.scan(2), kept);
  { std::ofstream(f.scan(2), std::ios::app) << ' '; }
  const std::filesystem::path moved = f.scan(4).string() + ".moved";
  std::filesystem::rename(f.scan(4), moved);
  const std::string out = refused(2);
  CHECK_THAT(out, Contains("2 of the 5 scans to refit are missing or changed since their fit (nothing stored"));
  CHECK_THAT(out, Contains("subject 'mh8100_0002': " + std::filesystem::canonical(f.scan(2)).string() + ": "));
  CHECK_THAT(out, Contains("bytes, fitted from"));
  CHECK_THAT(out, Contains("subject 'mh8100_0004'") && Contains("not found"));
  nothing_stored();

  // The scans' folder moved: relocate-scans points the database at it once every file there is
  // the one fitted, and refuses (changing nothing) while one is not.
  std::filesystem::rename(moved, f.scan(4));
  const std::filesystem::path old_scans = f.dir / "scans", new_scans = f.dir / "moved-scans";
  std::filesystem::rename(old_scans, new_scans);
  const auto wrong = test::run_cli("db relocate-scans " + f.db + " " + old_scans.string() + " " + new_scans.string());
  CHECK(wrong.code == 1);
  CHECK_THAT(wrong.output, Contains("1 of the 5 scans under") && Contains("subject 'mh8100_0002'") && Contains("(nothing changed)"));
  CHECK(test::scalar_text(f.db, "SELECT count(*) FROM scans WHERE source_path LIKE '%/moved-scans/%'") == "0");
  std::filesystem::copy_file(kept, new_scans / "mh8100_0002" / "scan.ply", std::filesystem::copy_options::overwrite_existing);
  const auto relocated = test::run_cli("db relocate-scans " + f.db + " " + old_scans.string() + " " + new_scans.string());
  CHECK(relocated.code == 0);
  CHECK_THAT(relocated.output, Contains("5 scans now under " + new_scans.lexically_normal().string()));
  CHECK(test::scalar_text(f.db, "SELECT count(*) FROM scans WHERE source_path LIKE '%/moved-scans/%'") == "5");
  CHECK_THAT(test::run_cli("db relocate-scans " + f.db + " " + old_scans.string() + " " + new_scans.string()).output,
             Contains("no stored scan lies under"));

  CHECK_THAT(test::run_cli("db register " + f.db + " --rounds 0").output, Contains("--rounds"));
  CHECK_THAT(test::run_cli("db register " + f.db + " --show").output, Contains("no coregistration round in"));
  // A database without scans has nothing to coregister.
  const std::string empty = (f.dir / "empty.bodydb").string();
  REQUIRE(test::run_cli("db init " + empty).code == 0);
  CHECK_THAT(test::run_cli("db register " + empty).output, Contains("no subject's newest fit is of a stored scan"));
}
