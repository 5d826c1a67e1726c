#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "body/population.h"
#include "common/blas_threads.h"
#include "common/errors.h"
#include "common/text.h"
#include "match/body_rig.h"
#include "helpers.h"
#include "store/manifest.h"
#include "mesh/mesh_file.h"
#include "store/catalogue.h"
#include "store/database.h"
#include "app/export.h"
#include "app/import.h"
#include "store/inspect.h"
#include "store/manifest.h"
#include "store/merge.h"
#include "app/template_record.h"

using namespace bodyspace;
using Catch::Matchers::Contains;

namespace {
// Writes one generated body as bodies/<name>.ply and returns its positions.
mesh::Points write_body(const test::TempDir& dir, const std::string& name, std::uint64_t seed) {
  return test::write_drawn_body(dir.path(), name, seed);
}

app::ImportOptions quiet() {
  app::ImportOptions o;
  o.progress = false;
  return o;
}

std::int64_t count(const store::Connection& db, const std::string& table) { return db.scalar("SELECT count(*) FROM " + table); }
}  // namespace

TEST_CASE("the database refuses demographics outside its rules, naming the rule", "[store][import][data]") {
  test::TempDir dir;
  store::Connection db = store::create_database(dir / "a.bodydb");
  store::SubjectRecord s;
  s.external_id = "p1";
  s.sex = 'F';
  s.age_years = 30;
  s.height_m = 1.65;
  s.weight_kg = 60;
  store::insert_subject(db, s);
  auto refused = [&](store::SubjectRecord bad, const char* what) {
    try {
      store::insert_subject(db, bad);
    } catch (const Error& e) {
      CHECK(e.kind() == ErrorKind::database);
      CHECK_THAT(e.what(), Contains(bad.external_id) && Contains(what));
      return;
    }
    FAIL("accepted " << bad.external_id);
  };
  store::SubjectRecord b = s;
  b.external_id = "p2";
  b.sex = 'X';
  refused(b, "CHECK constraint failed");
  b.sex = 'M';
  b.height_m = -1.7;
  refused(b, "height_m");
  b.height_m = 1.7;
  b.weight_kg = 0;
  refused(b, "weight_kg");
  b = s;
  refused(b, "UNIQUE");  // the same external id twice
  b.external_id = "p3";
  b.attributes_json = "[1, 2]";
  refused(b, "attributes");
  // A fit of a subject that does not exist breaks a foreign key.
  const auto& t = test::makehuman().body_template();
  const store::BodyCodec codec(t.mesh.positions, t.mesh.triangles);
  store::FitRecord f;
  f.subject_id = 999;
  f.template_id = 999;
  CHECK_THROWS_WITH(store::insert_fit(db, f, codec, t.mesh.positions), Contains("FOREIGN KEY"));
}

TEST_CASE("an import takes the good rows, reports each bad one, and a rerun adds nothing", "[store][import][data]") {
  test::TempDir dir;
  const mesh::Points a = write_body(dir, "a", 1);
  write_body(dir, "b", 2);
  test::write_text(dir / "notamesh.ply", "ply\nformat ascii 1.0\nelement vertex 3\nend_header\n");
  test::write_text(dir / "markers.csv", "name,x,y,z\nsellion,0,0.6,0.1\n");
  test::write_text(dir / "manifest.csv",
                   "subject,sex,age_years,height_m,weight_kg,ethnicity,fitted,scan,markers,site\n"
                   "a,F,30,1.62,58,asian,bodies/a.ply,,,\"Leeds, UK\"\n"
                   "missing,F,31,1.60,55,,bodies/nope.ply,,,Leeds\n"
                   "badsex,X,40,1.70,70,,bodies/b.ply,,,Leeds\n"
                   "short,M,40,-1.70,70,,bodies/b.ply,,,Leeds\n"
                   "b,M,45,1.78,80,,bodies/b.ply,,,York\n"
                   "scanned,M,50,1.75,75,,,notamesh.ply,markers.csv,York\n");
  store::Connection db = store::create_database(dir / "a.bodydb");
  const app::ImportSummary s = app::import_manifest(db, dir / "manifest.csv", app::makehuman_template_record(test::makehuman()), quiet());
  CHECK(s.imported == 2);
  CHECK(s.failed == 4);
  REQUIRE(s.failures.size() == 4);
  CHECK(s.failures[0].line == 3);
  CHECK_THAT(s.failures[0].reason, Contains("nope.ply"));
  CHECK(s.failures[1].line == 4);
  CHECK_THAT(s.failures[1].reason, Contains("sex 'X'"));
  CHECK(s.failures[2].line == 5);
  CHECK_THAT(s.failures[2].reason, Contains("height_m"));
  CHECK(s.failures[3].line == 7);
  CHECK_THAT(s.failures[3].reason, Contains("notamesh.ply"));
  CHECK(count(db, "subjects") == 2);
  CHECK(count(db, "fits") == 2);
  CHECK(count(db, "bodies") == 2);
  // Free attributes and the demographics arrive; the body comes back in template order.
  CHECK(db.scalar("SELECT count(*) FROM subjects WHERE json_extract(attributes, '$.site') = 'Leeds, UK' AND ethnicity = 'asian'") == 1);
  store::CodecCache codecs(db);
  const mesh::Mesh back = app::subject_body(db, codecs, "a");
  CHECK((back.positions - a).cwiseAbs().maxCoeff() <= 1e-4);
  CHECK(back.triangles == test::makehuman().body_template().mesh.triangles);
  // Rerun: everything good is already there.
  const app::ImportSummary again = app::import_manifest(db, dir / "manifest.csv", app::makehuman_template_record(test::makehuman()), quiet());
  CHECK(again.imported == 0);
  CHECK(again.skipped == 2);
  CHECK(again.failed == 4);
  CHECK(count(db, "fits") == 2);
  CHECK(store::check_database(db).problems.empty());
}

TEST_CASE("import, export and merge from the command line", "[store][cli][data]") {
  test::TempDir dir;
  write_body(dir, "a", 1);
  write_body(dir, "b", 2);
  test::write_text(dir / "one.csv", "subject,sex,age_years,height_m,weight_kg,fitted\na,F,30,1.62,58,bodies/a.ply\nshared,M,40,1.8,80,bodies/b.ply\n");
  test::write_text(dir / "two.csv", "subject,sex,age_years,height_m,weight_kg,fitted\nb,M,45,1.78,80,bodies/b.ply\nshared,M,40,1.8,80,bodies/a.ply\n");
  const std::string one = (dir / "one.bodydb").string(), two = (dir / "two.bodydb").string(), all = (dir / "all.bodydb").string();
  CHECK(test::run_cli("db init " + one).code == 0);
  const auto imp = test::run_cli("-q import " + one + " --manifest " + (dir / "one.csv").string());
  CHECK(imp.code == 0);
  CHECK_THAT(imp.output, Contains("imported 2"));
  CHECK(test::run_cli("-q import " + two + " --create --jobs 2 --manifest " + (dir / "two.csv").string()).code == 0);
  // A model in one shard: the merge keeps it whole, its members renumbered, its counts and options.
  REQUIRE(test::run_cli("-q model build " + two + " pair -k 1 --features ''").code == 0);
  const auto merged = test::run_cli("db merge " + all + " " + one + " " + two);
  CHECK(merged.code == 0);
  CHECK_THAT(merged.output, Contains("3 subjects (1 in several inputs)") && Contains("4 fits") && Contains("1 model(s)"));
  {
    const auto shown = nlohmann::json::parse(test::run_cli("model show " + all + " pair --json").output);
    CHECK(shown.at("members") == 2);
    CHECK(shown.at("components") == 1);
    CHECK(test::scalar_text(all, "SELECT component_count || ',' || member_count FROM models WHERE name = 'pair'") == "1,2");
    // Its members are the merged database's fits of the shard's subjects.
    CHECK(test::scalar_text(all, "SELECT count(*) FROM models m, json_each(m.members) j JOIN fits f ON f.id = j.value "
                                 "JOIN subjects s ON s.id = f.subject_id WHERE s.external_id IN ('b', 'shared')") == "2");
  }
  const auto info = test::run_cli("db info " + all);
  CHECK_THAT(info.output, Contains("3 (1 F, 2 M)") && Contains("schema version  " + std::to_string(store::schema_version())));
  CHECK(test::run_cli("db check " + all).code == 0);
  // Every fit carries its pose through the import and the merge, and the template its rig.
  {
    const store::Connection merged_db = store::open_database(all, false);
    CHECK(merged_db.scalar("SELECT count(*) FROM fit_poses") == 4);
    // One row a joint other than the root (the body's own rotation), for each fit.
    const auto turned_joints = static_cast<std::int64_t>(body::major_joints().size()) - 1;
    CHECK(merged_db.scalar("SELECT count(*) FROM fit_joint_rotations") == 4 * turned_joints);
    CHECK(merged_db.scalar("SELECT count(*) FROM fits f JOIN fit_poses p ON p.fit_id = f.id") == 4);
    CHECK(merged_db.scalar("SELECT count(*) FROM templates WHERE rig IS NOT NULL") == 1);
  }
  // OUT exists: refused, and it is left as it was.
  const auto exists = test::run_cli("db merge " + all + " " + one);
  CHECK(exists.code != 0);
  CHECK_THAT(exists.output, Contains("exists"));
  // The shared subject's latest fit is the one merged last (from two.bodydb: body a).
  CHECK(test::run_cli("export " + all + " --subject shared --out " + (dir / "shared.obj").string()).code == 0);
  const mesh::Mesh shared = mesh::read_mesh(dir / "shared.obj");
  const mesh::Mesh a = mesh::read_mesh(dir / "bodies" / "a.ply");
  CHECK((shared.positions - a.positions).cwiseAbs().maxCoeff() < 2e-4);
  const auto sel = test::run_cli("export " + all + " --where \"sex = 'M'\" --format drc --out " + (dir / "men").string());
  CHECK(sel.code == 0);
  CHECK_THAT(sel.output, Contains("wrote 2 bodies"));
  CHECK(std::filesystem::exists(dir / "men" / "shared.drc"));
  const auto inject = test::run_cli("export " + all + " --where \"1; DELETE FROM subjects\" --out " + (dir / "x").string());
  CHECK(inject.code != 0);
  const auto unknown = test::run_cli("export " + all + " --subject nobody --out " + (dir / "n.ply").string());
  CHECK(unknown.code != 0);
  CHECK_THAT(unknown.output, Contains("no subject 'nobody'"));
  // Demographics that disagree between shards stop the merge, and nothing is written.
  test::write_text(dir / "three.csv", "subject,sex,age_years,height_m,weight_kg,fitted\nshared,F,41,1.7,70,bodies/a.ply\n");
  const std::string three = (dir / "three.bodydb").string();
  CHECK(test::run_cli("-q import " + three + " --create --manifest " + (dir / "three.csv").string()).code == 0);
  const auto clash = test::run_cli("db merge " + (dir / "bad.bodydb").string() + " " + one + " " + three);
  CHECK(clash.code != 0);
  CHECK_THAT(clash.output, Contains("three.bodydb") && Contains("shared") && Contains("other demographics"));
  CHECK(!std::filesystem::exists(dir / "bad.bodydb"));
  // Some rows failed: the exit code says so.
  test::write_text(dir / "bad.csv", "subject,sex,age_years,height_m,weight_kg,fitted\nz,Q,30,1.6,50,bodies/a.ply\n");
  const auto bad = test::run_cli("-q import " + one + " --manifest " + (dir / "bad.csv").string());
  CHECK(bad.code == 1);
  CHECK_THAT(bad.output, Contains("bad.csv:2") && Contains("sex 'Q'"));
}

TEST_CASE("kill -9 in the middle of an import leaves a sound database, readers see whole subjects, a rerun completes it",
          "[store][import][data]") {
  test::TempDir dir;
  write_body(dir, "a", 1);
  std::string manifest = "subject,sex,age_years,height_m,weight_kg,fitted\n";
  const int rows = 200;  // the reader stops at a quarter: the import is still running then, whatever the build
  for (int i = 0; i < rows; ++i) manifest += "s" + std::to_string(i) + ",F,30,1.62,58,bodies/a.ply\n";
  test::write_text(dir / "m.csv", manifest);
  const std::filesystem::path db_path = dir / "k.bodydb";
  { store::create_database(db_path); }
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    execl(BODYSPACE_CLI_PATH, BODYSPACE_CLI_PATH, "-q", "import", db_path.c_str(), "--manifest", (dir / "m.csv").c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  // Read while it writes: every subject a reader sees has its fit (one transaction each).
  std::int64_t seen = 0;
  int polls = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  {
    store::Connection reader = store::open_database(db_path, false);
    store::CodecCache codecs(reader);
    while (seen < rows / 4 && std::chrono::steady_clock::now() < deadline) {
      reader.exec("BEGIN");
      const std::int64_t subjects = reader.scalar("SELECT count(*) FROM subjects");
      const std::int64_t bodies = reader.scalar("SELECT count(*) FROM bodies");
      CHECK(subjects == bodies);
      if (bodies > 0) {
        const std::int64_t latest = reader.scalar("SELECT max(fit_id) FROM bodies");
        CHECK(store::load_fit_positions(reader, codecs, latest).rows() == 13380);
      }
      reader.exec("COMMIT");
      seen = subjects;
      ++polls;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  INFO("polls while importing: " << polls << ", subjects seen: " << seen);
  CHECK(polls > 1);
  {
    const store::Connection db = store::open_database(db_path, false);
    const std::int64_t stored = count(db, "subjects");
    CHECK(stored >= seen);
    CHECK(stored < rows);  // it really was killed halfway
    CHECK(count(db, "fits") == stored);
    CHECK(store::check_database(db).problems.empty());
  }
  const auto rerun = test::run_cli("-q import " + db_path.string() + " --manifest " + (dir / "m.csv").string());
  CHECK(rerun.code == 0);
  const store::Connection db = store::open_database(db_path, false);
  CHECK(count(db, "subjects") == rows);
  CHECK(count(db, "fits") == rows);
  CHECK(db.scalar("SELECT count(DISTINCT external_id) FROM subjects") == rows);
  CHECK(store::check_database(db).problems.empty());
}

TEST_CASE("merging databases whose templates differ under one name is refused", "[store][data]") {
  test::TempDir dir;
  store::TemplateRecord t = app::makehuman_template_record(test::makehuman());
  {
    store::Connection a = store::create_database(dir / "a.bodydb");
    store::ensure_template(a, t);
  }
  {
    store::Connection b = store::create_database(dir / "b.bodydb");
    store::TemplateRecord other = t;
    std::swap(other.triangles(0, 1), other.triangles(0, 2));
    store::ensure_template(b, other);
    // The same name with other triangles in one database is refused too.
    CHECK_THROWS_WITH(store::ensure_template(b, t), Contains("other triangles"));
  }
  CHECK_THROWS_WITH(store::merge_databases(dir / "m.bodydb", {dir / "a.bodydb", dir / "b.bodydb"}),
                    Contains("b.bodydb") && Contains("template 'makehuman-base' differs"));
  CHECK(!std::filesystem::exists(dir / "m.bodydb"));
  const auto r = test::run_cli("db migrate " + (dir / "a.bodydb").string());
  CHECK(r.code == 0);
  CHECK_THAT(r.output, Contains("already current"));
}

TEST_CASE("a manifest row with a scan and markers is fitted on import, its scan recorded", "[store][import][fit][data]") {
  test::TempDir dir;
  const mesh::Points truth = write_body(dir, "a", 3);
  const auto sim = test::run_cli("-q scan-sim " + (dir / "bodies" / "a.ply").string() + " --seed 2 --out " + (dir / "scan").string());
  REQUIRE(sim.code == 0);
  test::write_text(dir / "m.csv", "subject,sex,age_years,height_m,weight_kg,scan,markers\nscanned,F,33,1.65,60,scan/scan.ply,scan/markers.csv\n");
  store::Connection db = store::create_database(dir / "s.bodydb");
  const app::ImportSummary s = app::import_manifest(db, dir / "m.csv", app::makehuman_template_record(test::makehuman()), quiet());
  REQUIRE(s.imported == 1);
  CHECK(db.scalar("SELECT count(*) FROM scans WHERE length(source_hash) = 16 AND vertex_count > 100000 AND json_array_length(markers) = 116") == 1);
  CHECK(db.scalar("SELECT count(*) FROM fits WHERE method = 'fit:fast' AND scan_id IS NOT NULL AND json_extract(metrics, '$.seconds') > 0") == 1);
  store::CodecCache codecs(db);
  const mesh::Mesh fitted = app::subject_body(db, codecs, "scanned");
  const double mean_error = (fitted.positions - truth).rowwise().norm().mean();
  CHECK(mean_error < 0.012);  // the registration's accuracy (issue 4), not the codec's
}

TEST_CASE("OpenBLAS's threads can be capped for parallel imports", "[store][import]") {
  // ./run installs libopenblas0-pthread, which Debian's alternatives make the BLAS; with
  // another BLAS there is nothing to cap and the call says so.
  const bool openblas = std::filesystem::exists("/usr/lib/x86_64-linux-gnu/openblas-pthread/libblas.so.3") &&
                        std::filesystem::canonical("/usr/lib/x86_64-linux-gnu/libblas.so.3").string().find("openblas") != std::string::npos;
  CHECK(limit_blas_threads(1) == openblas);
  limit_blas_threads(2);
}

TEST_CASE("malformed manifests are refused naming the file and line", "[store][import]") {
  test::TempDir dir;
  test::write_text(dir / "empty.csv", "");
  CHECK_THROWS_WITH(store::read_manifest(dir / "empty.csv"), Contains("empty.csv") && Contains("empty manifest"));
  test::write_text(dir / "h.csv", "subject,sex\n");
  CHECK_THROWS_WITH(store::read_manifest(dir / "h.csv"), Contains("h.csv:1") && Contains("'age_years'"));
  test::write_text(dir / "nobody.csv", "subject,sex,age_years,height_m,weight_kg\n");
  CHECK_THROWS_WITH(store::read_manifest(dir / "nobody.csv"), Contains("'fitted' column"));
  test::write_text(dir / "twice.csv", "subject,sex,sex,age_years,height_m,weight_kg,fitted\n");
  CHECK_THROWS_WITH(store::read_manifest(dir / "twice.csv"), Contains("'sex' appears twice"));
  // Row-level problems stay with their row.
  test::write_text(dir / "q.csv", "subject,sex,age_years,height_m,weight_kg,fitted\n\"a,F,30,1.6,50,x.ply\nb,F,30,1.6,50\n");
  const store::Manifest m = store::read_manifest(dir / "q.csv");
  REQUIRE(m.rows.size() == 2);
  CHECK(m.rows[0].line == 2);
  CHECK_THAT(m.rows[0].error, Contains("quoted field is not closed"));
  CHECK_THAT(m.rows[1].error, Contains("5 fields, the header has 6"));
}

TEST_CASE("manifests: text that is not UTF-8 is a row's error, not a crash (found by fuzz_manifest)", "[store]") {
  const std::string text = "subject,sex,age_years,height_m,weight_kg,fitted,shoe\n"
                           "a,F,30,1.6,60,a.ply,\x8a\x9b\n"
                           "b,M,40,1.8,80,b.ply,44\n";
  const store::Manifest m = store::parse_manifest(text, "dir/manifest.csv");
  REQUIRE(m.rows.size() == 2);
  CHECK_THAT(m.rows[0].error, Catch::Matchers::Contains("field 7 is not valid UTF-8"));
  CHECK(m.rows[1].error.empty());
  CHECK(m.rows[1].record.attributes_json == "{\"shoe\":44.0}");
  CHECK_THROWS_WITH(store::parse_manifest("subj\xff" "ect,sex\n", "m.csv"), Catch::Matchers::Contains("m.csv:1: the header is not valid UTF-8"));
  CHECK(valid_utf8("plain, caf\xc3\xa9, \xe2\x82\xac, \xf0\x9f\x98\x80"));
  CHECK_FALSE(valid_utf8("\xc0\xaf"));          // overlong
  CHECK_FALSE(valid_utf8("\xed\xa0\x80"));      // a surrogate
  CHECK_FALSE(valid_utf8("ok\xe2\x82"));        // cut short
}

TEST_CASE("an import stops at a full disk, keeping what it committed, instead of failing every later row", "[store][import][data]") {
  test::TempDir dir;
  std::string manifest = "subject,sex,age_years,height_m,weight_kg,fitted\n";
  write_body(dir, "body", 5);
  for (int i = 1; i <= 40; ++i) manifest += "p" + std::to_string(i) + ",F,30,1.65,60,bodies/body.ply\n";
  test::write_text(dir / "m.csv", manifest);
  const auto path = dir / "full.bodydb";
  store::Connection db = store::create_database(path);
  // The template alone takes most of a megabyte; a fit and its rows about 25 KB: the file may
  // grow by about ten fits and no more, as a disk that fills up would let it.
  const std::int64_t page_size = db.scalar("PRAGMA page_size");
  store::TemplateRecord t = app::makehuman_template_record(test::makehuman());
  store::ensure_template(db, t);
  const std::int64_t pages = db.scalar("PRAGMA page_count");
  db.exec("PRAGMA max_page_count = " + std::to_string(pages + 10 * 25 * 1024 / page_size));
  std::string message;
  try {
    app::import_manifest(db, dir / "m.csv", app::makehuman_template_record(test::makehuman()), quiet());
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::database);
    message = e.what();
  }
  CHECK_THAT(message, Contains("full") && Contains("import stopped at line") && Contains("rerun the import to finish"));
  const std::int64_t kept = count(db, "subjects");
  CHECK(kept > 0);
  CHECK(kept < 40);
  CHECK(count(db, "fits") == kept);
  CHECK(count(db, "fit_measurements") == kept);
  CHECK(store::check_database(db).problems.empty());
  // With room again, the rerun finishes the manifest without duplicates.
  db.exec("PRAGMA max_page_count = 1073741823");
  const app::ImportSummary s = app::import_manifest(db, dir / "m.csv", app::makehuman_template_record(test::makehuman()), quiet());
  CHECK(s.imported == 40 - kept);
  CHECK(s.skipped == kept);
  CHECK(count(db, "subjects") == 40);
}

TEST_CASE("import --prior makehuman: a scan row is fitted in MakeHuman's space of the row's sex first, nearer the truth than from the template",
          "[store][import][fit][data]") {
  test::TempDir dir;
  REQUIRE(test::run_cli("-q makehuman -n 1 --seed 61 --no-table -o " + (dir / "pop").string()).code == 0);
  REQUIRE(test::run_cli("-q scan-sim " + (dir / "pop").string() + " --seed 62 --out " + (dir / "scans").string()).code == 0);
  const store::Manifest pop = store::read_manifest(dir / "pop" / "manifest.csv");
  REQUIRE(pop.rows.size() == 1);
  const std::string subject = pop.rows[0].subject;
  const char sex = pop.rows[0].record.sex;
  test::write_text(dir / "m.csv", "subject,sex,age_years,height_m,weight_kg,scan,markers\n" + subject + "," + std::string(1, sex) +
                                      ",40,1.70,70,scans/" + subject + "/scan.ply,scans/" + subject + "/markers.csv\n");
  const mesh::Points truth = mesh::read_mesh(dir / "pop" / "bodies" / (subject + ".ply")).positions;
  auto imported_error = [&](const std::string& db_name, bool prior) {
    store::Connection db = store::create_database(dir / db_name);
    app::ImportOptions o = quiet();
    o.makehuman_prior = prior;
    o.makehuman = &test::makehuman();
    o.makehuman_space = {24, 10};  // small spaces: seconds to build under the sanitizers
    const app::ImportSummary s = app::import_manifest(db, dir / "m.csv", app::makehuman_template_record(test::makehuman()), o);
    REQUIRE(s.imported == 1);
    if (prior) {
      CHECK(db.scalar("SELECT count(*) FROM fits WHERE method = 'fit:makehuman-prior' AND scan_id IS NOT NULL AND "
                      "json_extract(metrics, '$.first_stage.space') = 'makehuman " + std::string(1, sex) + "'") == 1);
    }
    store::CodecCache codecs(db);
    return (app::subject_body(db, codecs, subject).positions - truth).rowwise().norm().mean();
  };
  const double from_template = imported_error("t.bodydb", false), with_prior = imported_error("p.bodydb", true);
  INFO("mean vertex error against the truth: from the template " << 1000 * from_template << " mm, with MakeHuman's space first "
                                                                  << 1000 * with_prior << " mm");
  CHECK(with_prior < 0.6 * from_template);
  CHECK(with_prior < 0.004);
  CHECK_THAT(test::run_cli("-q import " + (dir / "c.bodydb").string() + " --create --manifest " + (dir / "m.csv").string() +
                           " --prior makehuman --model men").output,
             Contains("--prior makehuman is for scans fitted from the template; --model fits them with a stored model: choose one"));
}
