// Shards of a manifest (import --shard), whole-database copies (db copy) and the Slurm job
// scripts (bodyspace slurm). The real cluster is tests/slurm/slurm_import_test.sh.
#include <catch2/catch.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <set>

#include "app/slurm_jobs.h"
#include "common/errors.h"
#include "common/file_util.h"
#include "common/process.h"
#include "helpers.h"
#include "store/database.h"
#include "store/manifest.h"

using namespace bodyspace;
using Catch::Matchers::Contains;

namespace {
// Every row of every table, every column (blobs as hex, through quote()), in their text's order: what
// a merge of shards must reproduce. Only the times rows were written (columns *_at) may differ.
std::string contents(const std::string& db) {
  const store::Connection c = store::open_database(db, false);
  std::string out;
  store::Statement tables = c.prepare("SELECT name FROM sqlite_master WHERE type = 'table' AND name NOT LIKE 'sqlite_%' ORDER BY name");
  while (tables.step()) {
    const std::string table = tables.text(0);
    store::Statement columns = c.prepare("SELECT name FROM pragma_table_info(?) ORDER BY cid");
    columns.bind(1, table);
    std::string row = "'" + table + "'";
    int n = 0;
    while (columns.step()) {
      const std::string col = columns.text(0);
      if (col.size() > 3 && col.compare(col.size() - 3, 3, "_at") == 0) continue;
      row += " || ',' || quote(\"" + col + "\")";
      ++n;
    }
    REQUIRE(n > 0);
    store::Statement rows = c.prepare("SELECT " + row + " FROM \"" + table + "\" ORDER BY 1");  // some have no rowid
    while (rows.step()) out += rows.text(0) + "\n";
  }
  return out;
}
}  // namespace

TEST_CASE("shards of a manifest: contiguous runs, every row in exactly one, sizes within one, I/N read strictly", "[store][shard]") {
  for (const size_t rows : {0, 1, 7, 8, 1000, 10007})
    for (const int count : {1, 3, 4, 8, 50}) {
      size_t next = 0, smallest = rows, largest = 0;
      for (int i = 1; i <= count; ++i) {
        const auto [first, last] = store::shard_rows(rows, {i, count});
        REQUIRE(first == next);  // contiguous and in order: shards merged in order give manifest order
        next = last;
        smallest = std::min(smallest, last - first);
        largest = std::max(largest, last - first);
      }
      INFO(rows << " rows in " << count << " shards");
      CHECK(next == rows);
      CHECK(largest - smallest <= 1);
    }
  const store::Shard s = store::parse_shard("3/8");
  CHECK((s.index == 3 && s.count == 8));
  for (const char* bad : {"0/4", "5/4", "2", "2/", "/4", "a/4", "2/4x", "-1/4", "2/0", ""})
    CHECK_THROWS_WITH(store::parse_shard(bad), Contains("shard '" + std::string(bad) + "'") && Contains("I/N"));
}

TEST_CASE("import --shard takes its rows only, and the shards merged equal the whole import", "[store][shard][data]") {
  test::TempDir dir;
  std::string manifest = "subject,sex,age_years,height_m,weight_kg,fitted\n";
  for (int i = 0; i < 5; ++i) {
    test::write_drawn_body(dir.path(), "p" + std::to_string(i), 40 + static_cast<std::uint64_t>(i));
    manifest += "p" + std::to_string(i) + ",F," + std::to_string(30 + i) + ",1.6,60,bodies/p" + std::to_string(i) + ".ply\n";
  }
  manifest += "broken,F,30,1.6,60,bodies/missing.ply\n";  // row 6: in shard 3 only
  test::write_text(dir / "m.csv", manifest);
  const std::string m = (dir / "m.csv").string();
  const std::string whole = (dir / "whole.bodydb").string();
  CHECK(test::run_cli("-q import " + whole + " --create --manifest " + m).code != 0);  // the broken row
  std::string shards;
  for (int i = 1; i <= 3; ++i) {
    const std::string shard = (dir / ("s" + std::to_string(i) + ".bodydb")).string();
    const auto r = test::run_cli("-q import " + shard + " --create --manifest " + m + " --shard " + std::to_string(i) + "/3");
    INFO(r.output);
    CHECK_THAT(r.output, Contains("shard " + std::to_string(i) + "/3: manifest rows " + std::to_string(2 * i - 1) + "-" +
                                  std::to_string(2 * i) + " (2 of them)"));
    if (i < 3) {
      CHECK(r.code == 0);  // the broken row is not theirs: not read, not reported
      CHECK_THAT(r.output, !Contains("missing.ply"));
      CHECK_THAT(r.output, Contains("imported 2, skipped 0"));
    } else {
      CHECK(r.code != 0);
      CHECK_THAT(r.output, Contains("m.csv:7") && Contains("missing.ply") && Contains("imported 1"));
    }
    // A rerun of a shard adds nothing.
    CHECK_THAT(test::run_cli("-q import " + shard + " --manifest " + m + " --shard " + std::to_string(i) + "/3").output,
               Contains("imported 0"));
    shards += " " + shard;
  }
  const std::string merged = (dir / "merged.bodydb").string();
  REQUIRE(test::run_cli("-q db merge " + merged + shards).code == 0);
  CHECK(contents(merged) == contents(whole));
  CHECK(test::scalar_text(merged, "SELECT group_concat(external_id) FROM (SELECT external_id FROM subjects ORDER BY id)") ==
        "p0,p1,p2,p3,p4");
  CHECK_THAT(test::run_cli("-q import " + merged + " --manifest " + m + " --shard 4/3").output, Contains("shard '4/3'"));
}

TEST_CASE("db copy: one consistent snapshot, whole or absent, never over a file unless asked", "[store][shard][data]") {
  test::TempDir dir;
  test::write_drawn_body(dir.path(), "a", 3);
  test::write_text(dir / "m.csv", "subject,sex,age_years,height_m,weight_kg,fitted\na,F,30,1.6,60,bodies/a.ply\n");
  const std::string from = (dir / "from.bodydb").string(), to = (dir / "to.bodydb").string();
  REQUIRE(test::run_cli("-q import " + from + " --create --manifest " + (dir / "m.csv").string()).code == 0);
  {
    // A reader holds the source open: what was committed may still be in its write-ahead log.
    const store::Connection reader = store::open_database(from, false);
    CHECK(reader.scalar("SELECT count(*) FROM fits") == 1);
    // A copy killed part-way left its temporary beside TO; the next copy clears it.
    test::write_text(dir / "to.bodydb.copying-999999999", "half a copy");
    const auto r = test::run_cli("db copy " + from + " " + to);
    CHECK(r.code == 0);
    CHECK_THAT(r.output, Contains("copied"));
  }
  CHECK(contents(to) == contents(from));
  CHECK(test::run_cli("-q db check " + to).code == 0);
  CHECK(!std::filesystem::exists(dir / "to.bodydb.copying-999999999"));
  const auto again = test::run_cli("db copy " + from + " " + to);
  CHECK(again.code != 0);
  CHECK_THAT(again.output, Contains("to.bodydb exists") && Contains("--replace"));
  CHECK(test::run_cli("-q db copy " + from + " " + to + " --replace").code == 0);
  test::write_text(dir / "junk.bodydb", "not a database at all, just text");
  const auto junk = test::run_cli("db copy " + (dir / "junk.bodydb").string() + " " + (dir / "j2.bodydb").string());
  CHECK(junk.code != 0);
  CHECK_THAT(junk.output, Contains("junk.bodydb"));
  CHECK(!std::filesystem::exists(dir / "j2.bodydb"));
}

TEST_CASE("bodyspace slurm writes an array job, a merge job after it and a submit script, quoting what it must", "[store][shard][cli]") {
  test::TempDir dir;
  // A folder with a space and a quote: every path in the scripts must survive the shell.
  const std::filesystem::path odd = dir / "survey 'A'";
  std::string manifest = "subject,sex,age_years,height_m,weight_kg,fitted\n";
  for (int i = 0; i < 10; ++i) manifest += "p" + std::to_string(i) + ",F,30,1.6,60,b" + std::to_string(i) + ".ply\n";
  test::write_text(odd / "m.csv", manifest);
  app::SlurmJobOptions o;
  o.manifest = odd / "m.csv";
  o.output = odd / "all.bodydb";
  o.work_dir = odd / "work";
  o.shards = 4;
  o.jobs_per_task = 2;
  o.partition = "short";
  o.time_limit = "01:00:00";
  o.sbatch_options = {"--account=lab"};
  o.program = "/opt/body space/bodyspace";
  o.data_dir = "/data/make'human";
  const app::SlurmJobFiles f = app::write_slurm_jobs(o);
  CHECK(f.manifest_rows == 10);
  for (const auto& script : {f.fit_script, f.merge_script, f.submit_script}) {
    INFO(script);
    REQUIRE(std::filesystem::exists(script));
    CHECK(::access(script.c_str(), X_OK) == 0);
    // bash parses it (no quoting mistakes).
    const ProcessResult parsed = run_process({"bash", "-n", script.string()});
    INFO(parsed.output);
    CHECK(parsed.exit_code == 0);
  }
  const std::string fit = read_file(f.fit_script), merge = read_file(f.merge_script), submit = read_file(f.submit_script);
  CHECK_THAT(fit, Contains("#SBATCH --array=1-4") && Contains("#SBATCH --cpus-per-task=2") && Contains("#SBATCH --partition=short") &&
                      Contains("#SBATCH --time=01:00:00") && Contains("#SBATCH --account=lab") && Contains("--shard \"$shard/4\"") &&
                      Contains("--jobs 2") && Contains("bodyspace='/opt/body space/bodyspace'") &&
                      Contains("BODYSPACE_MAKEHUMAN_DATA='/data/make'\\''human'") && Contains("trap on_term TERM"));
  CHECK_THAT(merge, Contains("db merge") && Contains("seq 1 4") && Contains("db copy"));
  CHECK_THAT(submit, Contains("--dependency=afterok:$fit"));
  CHECK(std::filesystem::is_directory(f.shard_dir));
  CHECK(std::filesystem::is_directory(f.log_dir));
  CHECK(app::shard_file_name(2, 4) == "shard-2-of-4.bodydb");

  // What cannot make a run is refused before anything is submitted.
  test::write_text(odd / "all.bodydb", "");
  CHECK_THROWS_WITH(app::write_slurm_jobs(o), Contains("all.bodydb exists"));
  std::filesystem::remove(odd / "all.bodydb");
  app::SlurmJobOptions none = o;
  none.shards = 0;
  CHECK_THROWS_WITH(app::write_slurm_jobs(none), Contains("--shards"));
  app::SlurmJobOptions missing = o;
  missing.manifest = odd / "nope.csv";
  CHECK_THROWS_WITH(app::write_slurm_jobs(missing), Contains("nope.csv"));
  const std::string m = "'" + (dir / "plain.csv").string() + "'";
  test::write_text(dir / "plain.csv", manifest);
  const auto no_models = test::run_cli("slurm " + (dir / "x.bodydb").string() + " --manifest " + m + " --shards 2 --dir " +
                                       (dir / "w").string() + " --model men");
  CHECK(no_models.code != 0);
  CHECK_THAT(no_models.output, Contains("--models-from"));
  // No sbatch to submit with: a clear error (the scripts are written, to submit by hand).
  const ProcessResult no_sbatch = run_process({"env", "PATH=/nonexistent", BODYSPACE_CLI_PATH, "slurm", (dir / "y.bodydb").string(),
                                               "--manifest", (dir / "plain.csv").string(), "--shards", "2", "--dir",
                                               (dir / "w2").string(), "--submit"});
  CHECK(no_sbatch.exit_code != 0);
  CHECK_THAT(no_sbatch.output, Contains("cannot run 'sbatch'"));
  CHECK(std::filesystem::exists(dir / "w2" / "fit.sbatch"));
}
