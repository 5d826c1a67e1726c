// Stored measurements (issue 17): taken when a fit is stored, joined by the bodies view, the
// same as the query functions give on the decoded body, dropped when a body changes, taken
// again by `db measure`, copied by merge, and filled by `db migrate` for an older database.
#include <catch2/catch.hpp>

#include <algorithm>

#include "anthropometry/stored_measurements.h"
#include "helpers.h"
#include "store/database.h"

using namespace bodyspace;
using Catch::Matchers::Contains;

namespace {
std::string run_query(const std::string& db, const std::string& sql) {
  const auto r = test::run_cli("query " + db + " \"" + sql + "\" --format csv");
  REQUIRE(r.code == 0);
  return r.output;
}
}  // namespace

TEST_CASE("stored measurements: taken at import, in the bodies view, kept current, measured again, merged, migrated", "[store][measurements][cli][data]") {
  test::TempDir dir;
  const std::string pop = (dir / "pop").string(), db = (dir / "m.bodydb").string();
  REQUIRE(test::run_cli("-q makehuman -n 10 --seed 6 --no-table -o " + pop).code == 0);
  REQUIRE(test::run_cli("-q import " + db + " --create --manifest " + pop + "/manifest.csv").code == 0);
  // The table's columns are the program's list.
  {
    store::Connection c = store::open_database(db, false);
    store::Statement st = c.prepare("SELECT name FROM pragma_table_info('fit_measurements') WHERE name NOT IN ('fit_id', 'measured_at') ORDER BY cid");
    std::vector<std::string> columns, program;
    while (st.step()) columns.push_back(st.text(0));
    for (const auto& column : anthropometry::measurement_columns()) program.push_back(column.column);
    std::sort(columns.begin(), columns.end());
    std::sort(program.begin(), program.end());
    CHECK(columns == program);
    // And the bodies view shows every one.
    for (const auto& name : program) CHECK(c.scalar("SELECT count(*) FROM pragma_table_info('bodies') WHERE name = '" + name + "'") == 1);
  }
  // Every fit measured at import, on the body as stored: the same values as the functions give.
  CHECK(test::scalar_text(db, "SELECT count(*) FROM bodies WHERE stature_m IS NOT NULL AND waist_girth_m IS NOT NULL AND calf_girth_m IS NOT NULL") == "10");
  CHECK_THAT(run_query(db, "SELECT sum(abs(stature_m - stature(mesh)) < 1e-12 AND abs(surface_area_m2 - surface_area(mesh)) < 1e-12 AND "
                       "abs(volume_m3 - volume(mesh)) < 1e-12 AND abs(waist_girth_m - circumference(mesh, 'waist')) < 1e-12 AND "
                       "abs(hip_girth_m - circumference(mesh, 'hip')) < 1e-12) AS same FROM bodies"),
             Contains("same\n10"));
  // A survey's question, answered from columns.
  CHECK_THAT(run_query(db, "SELECT count(*) AS n, round(avg(waist_girth_m), 6) > 0.5 AS plausible FROM bodies WHERE stature_m > 1.0"),
             Contains("n,plausible\n10,1"));
  // A fit whose body changes loses its measurements; db check says so, db measure takes them again.
  {
    store::Connection c = store::open_database(db, true);
    c.exec("UPDATE fits SET positions = positions WHERE id = 3");
  }
  CHECK(test::scalar_text(db, "SELECT count(*) FROM fit_measurements") == "9");
  const auto check = test::run_cli("db check " + db);
  CHECK(check.code == 0);
  CHECK_THAT(check.output, Contains("1 fits have no stored measurements"));
  const auto measure = test::run_cli("-q db measure " + db);
  CHECK(measure.code == 0);
  CHECK_THAT(measure.output, Contains("measured 1 fits"));
  CHECK(test::scalar_text(db, "SELECT count(*) FROM fit_measurements") == "10");
  CHECK_THAT(test::run_cli("-q db measure " + db + " --all").output, Contains("measured 10 fits"));
  // Merged with their fits (the ids renumbered).
  const std::string merged = (dir / "merged.bodydb").string();
  REQUIRE(test::run_cli("db merge " + merged + " " + db).code == 0);
  CHECK(test::scalar_text(merged, "SELECT count(*) FROM bodies WHERE stature_m IS NOT NULL") == "10");
  CHECK(test::scalar_text(merged, "SELECT group_concat(round(stature_m, 9)) FROM (SELECT stature_m FROM bodies ORDER BY subject)") ==
        test::scalar_text(db, "SELECT group_concat(round(stature_m, 9)) FROM (SELECT stature_m FROM bodies ORDER BY subject)"));
  // A database from before stored measurements (schema version 3): db migrate adds the table and
  // measures every fit it holds.
  {
    store::Connection c = store::open_database(db, true);
    c.exec("DROP TABLE registration_round_fits; DROP TABLE registration_rounds;"
           "DROP VIEW calibrated_bodies; DROP TABLE measurement_calibrations; DROP TABLE calibrations;"
           "DROP TRIGGER fit_measurements_stale; DROP TABLE fit_measurements; DROP VIEW bodies;"
           "CREATE VIEW bodies AS SELECT s.id AS subject_id, s.external_id AS subject, s.sex, s.age_years, s.height_m, s.weight_kg, "
           "s.weight_kg / (s.height_m * s.height_m) AS bmi, s.ethnicity, s.attributes, f.id AS fit_id, f.template_id, f.method, "
           "f.max_error_m, f.created_at AS fitted_at FROM subjects s JOIN fits f ON f.id = (SELECT max(id) FROM fits WHERE subject_id = s.id);"
           "PRAGMA user_version = 3");
  }
  const auto old = test::run_cli("query " + db + " \"SELECT 1\"");
  CHECK(old.code != 0);
  CHECK_THAT(old.output, Contains("bodyspace db migrate"));
  const auto migrated = test::run_cli("-q db migrate " + db);
  CHECK(migrated.code == 0);
  CHECK_THAT(migrated.output, Contains("applied 6 migration(s)") && Contains("measured 10 fits"));
  CHECK_THAT(run_query(db, "SELECT sum(abs(stature_m - stature(mesh)) < 1e-12) AS same FROM bodies"), Contains("same\n10"));
}

TEST_CASE("a damaged fit is named by its id and subject in queries, export, db measure and model build, which can skip it",
          "[store][measurements][cli][data]") {
  test::TempDir dir;
  const std::string pop = (dir / "pop").string(), db = (dir / "d.bodydb").string();
  REQUIRE(test::run_cli("-q makehuman -n 5 --seed 2 --no-table -o " + pop).code == 0);
  REQUIRE(test::run_cli("-q import " + db + " --create --manifest " + pop + "/manifest.csv").code == 0);
  {
    // Bytes in the middle of fit 3's blob flipped, as a bad disk sector would.
    store::Connection c = store::open_database(db, true);
    store::Statement read = c.prepare("SELECT positions FROM fits WHERE id = 3");
    REQUIRE(read.step());
    std::string blob(read.blob(0));
    read.finalize();
    for (std::size_t i = 200; i < 260; ++i) blob[i] = static_cast<char>(blob[i] ^ 0x55);
    store::Statement write = c.prepare("UPDATE fits SET positions = ? WHERE id = 3");
    write.bind_blob(1, blob).run();
  }
  const auto q = test::run_cli("query " + db + " \"SELECT avg(stature(mesh)) FROM bodies\"");
  CHECK(q.code != 0);
  CHECK_THAT(q.output, Contains("cannot be decoded") && Contains("fit 3 of subject 'mh2_0003'"));
  // The whole-database commands find it before they start: nothing is written or measured,
  // and the message says how to go on without it.
  const std::string damaged = "fit 3 of subject 'mh2_0003': checksum mismatch";
  const auto m = test::run_cli("-q db measure " + db + " --all");
  CHECK(m.code != 0);
  CHECK_THAT(m.output, Contains("1 of the 5 fits are damaged") && Contains(damaged) && Contains("--skip-damaged"));
  const std::string out = (dir / "out").string();
  const auto e = test::run_cli("export " + db + " --all --out " + out);
  CHECK(e.code != 0);
  CHECK_THAT(e.output, Contains(damaged));
  CHECK(!std::filesystem::exists(dir / "out" / "mh2_0001.ply"));
  const auto b = test::run_cli("-q model build " + db + " all -k 2");
  CHECK(b.code != 0);
  CHECK_THAT(b.output, Contains(damaged));
  // --skip-damaged: the others, and the damaged one listed.
  const auto ms = test::run_cli("-q db measure " + db + " --all --skip-damaged");
  CHECK(ms.code == 0);
  CHECK_THAT(ms.output, Contains("measured 4 fits") && Contains("skipped 1 damaged") && Contains("skipped damaged " + damaged));
  const auto es = test::run_cli("export " + db + " --all --skip-damaged --out " + out);
  CHECK(es.code == 0);
  CHECK_THAT(es.output, Contains("wrote 4 bodies") && Contains("skipped damaged " + damaged));
  CHECK(!std::filesystem::exists(dir / "out" / "mh2_0003.ply"));
  CHECK(std::filesystem::exists(dir / "out" / "mh2_0004.ply"));
  const auto bs = test::run_cli("-q model build " + db + " all -k 2 --skip-damaged");
  CHECK(bs.code == 0);
  CHECK_THAT(bs.output, Contains("of 4 bodies") && Contains("skipped damaged " + damaged));
  // db check lists it too.
  const auto check = test::run_cli("-q db check " + db);
  CHECK(check.code != 0);
  CHECK_THAT(check.output, Contains("fit 3"));
}
