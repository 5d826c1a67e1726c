// Crash safety of the store: the bodyspace CLI killed with SIGKILL at random points of an
// import, a merge and a CREATE MODEL. After every kill the database passes `db check`
// (integrity, foreign keys, every fit decoded, every model loaded whole), each stored
// subject has its fit, and a rerun completes with no duplicates. Then two writers at once.
#include <catch2/catch.hpp>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "helpers.h"
#include "store/database.h"
#include "store/inspect.h"
#include "store/models.h"

using namespace bodyspace;
using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {
using SteadyClock = std::chrono::steady_clock;

// `rows` subjects named PREFIX0.., both sexes, over up to twelve different bodies (six a sex).
void write_manifest(const fs::path& path, const std::string& prefix, int rows) {
  std::string text = "subject,sex,age_years,height_m,weight_kg,fitted\n";
  for (int i = 0; i < rows; ++i)
    text += prefix + std::to_string(i) + "," + (i % 2 ? "M" : "F") + "," + std::to_string(20 + i % 50) + "," +
            std::to_string(1.55 + 0.005 * (i % 60)) + "," + std::to_string(50 + i % 40) + ",bodies/b" + std::to_string(i % 12) +
            ".ply\n";
  test::write_text(path, text);
}

// In a forked child before exec: its output goes nowhere. (dup2 on the descriptors, not
// freopen, which would flush the parent's buffered output a second time.)
void silence_output() {
  const int null = open("/dev/null", O_WRONLY);
  if (null < 0 || dup2(null, 1) < 0 || dup2(null, 2) < 0) _exit(126);
}

struct Outcome {
  bool killed = false;  ///< still running when the signal came: a real kill point
  int exit_code = -1;   ///< when it finished first
  double seconds = 0;
};

// Runs the CLI and kills it after `delay` seconds, unless it ends first.
Outcome run_and_kill(const std::vector<std::string>& args, double delay) {
  const auto start = SteadyClock::now();
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    std::vector<char*> argv{const_cast<char*>(BODYSPACE_CLI_PATH)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    silence_output();
    execv(BODYSPACE_CLI_PATH, argv.data());
    _exit(127);
  }
  Outcome o;
  int status = 0;
  const auto deadline = start + std::chrono::duration<double>(delay);
  while (SteadyClock::now() < deadline) {
    if (waitpid(child, &status, WNOHANG) == child) {
      o.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      o.seconds = std::chrono::duration<double>(SteadyClock::now() - start).count();
      return o;
    }
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  kill(child, SIGKILL);
  waitpid(child, &status, 0);
  o.killed = WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
  if (!o.killed) o.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  o.seconds = std::chrono::duration<double>(SteadyClock::now() - start).count();
  return o;
}

// How long the whole command takes when nobody kills it (it must succeed).
double full_run_seconds(const std::vector<std::string>& args) {
  const Outcome o = run_and_kill(args, 3600);
  REQUIRE(o.exit_code == 0);
  return o.seconds;
}

std::int64_t scalar_of(const fs::path& db, const std::string& sql) { return store::open_database(db, false).scalar(sql); }

// What must hold after any kill: the database is sound (models included), each subject has
// exactly one fit, no subject twice. Returns the number of subjects (0 when there is no
// database yet: the kill came before or during its creation, which left nothing or an
// empty SQLite file that `--create` takes over).
std::int64_t check_sound(const fs::path& db) {
  if (!store::is_bodyspace_database(db)) return 0;
  const store::Connection c = store::open_database(db, false);
  const store::CheckReport report = store::check_database(c);
  for (const auto& p : report.problems) FAIL_CHECK(db.string() << ": " << p);
  const std::int64_t subjects = c.scalar("SELECT count(*) FROM subjects");
  CHECK(c.scalar("SELECT count(*) FROM fits") == subjects);
  CHECK(c.scalar("SELECT count(*) FROM subjects WHERE id NOT IN (SELECT subject_id FROM fits)") == 0);
  CHECK(c.scalar("SELECT count(DISTINCT external_id) FROM subjects") == subjects);
  return subjects;
}

void remove_database(const fs::path& db) {
  for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(db.string() + suffix);
}

int count_merge_leftovers(const fs::path& dir) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.path().filename().string().find(".merging-") != std::string::npos;
  return n;
}
}  // namespace

TEST_CASE("SIGKILL at 50+ random points of import, merge and CREATE MODEL never leaves a half-stored subject or model",
          "[store][crash][data]") {
  test::TempDir dir;
  for (int b = 0; b < 12; ++b) test::write_drawn_body(dir.path(), "b" + std::to_string(b), 11 + b);
  const int rows = 16;  // every row's import estimates a pose: more rows only slow the sanitizer build's run
  write_manifest(dir / "m.csv", "s", rows);
  write_manifest(dir / "other.csv", "t", rows);
  const fs::path db = dir / "k.bodydb", other = dir / "other.bodydb", merged = dir / "merged.bodydb";
  std::mt19937 rng(20261214);
  int kills = 0;

  // Import: the time a whole import takes sets the range of kill points. Every fifth
  // attempt, and every one after an import that finished, starts from no database, so
  // creation is cut short too and no attempt is a rerun with nothing left to do. The range
  // follows the latest whole import: one measured while other tests loaded the cores would
  // otherwise put most delays past the end once they stop, and every such attempt is a
  // whole import that kills nothing (the loop then ran 200 of them, 25 min in CI).
  const std::vector<std::string> import_args{"-q", "import", db.string(), "--create", "--manifest", (dir / "m.csv").string()};
  double import_s = full_run_seconds({"-q", "import", other.string(), "--create", "--manifest", (dir / "other.csv").string()});
  int import_kills = 0, creation_kills = 0;
  bool finished = false;
  for (int attempt = 0; import_kills < 24 && attempt < 200; ++attempt) {
    if (attempt % 5 == 0 || finished) remove_database(db);
    const bool fresh = !fs::exists(db);
    const Outcome o = run_and_kill(import_args, std::uniform_real_distribution<double>(0, 1.1 * import_s)(rng));
    finished = !o.killed;
    if (!o.killed) CHECK(o.exit_code == 0);
    if (fresh && !o.killed) import_s = o.seconds;
    const std::int64_t stored = check_sound(db);
    CHECK(stored <= rows);
    if (o.killed) ++import_kills, creation_kills += fresh && stored == 0;
  }
  INFO("import: " << import_kills << " kill points (" << creation_kills << " before the first subject), a whole import "
                  << import_s << " s");
  CHECK(import_kills >= 24);
  REQUIRE(full_run_seconds(import_args) > 0);
  CHECK(check_sound(db) == rows);
  kills += import_kills;

  // Merge: OUT appears whole (by a rename) or not at all; the inputs are never touched.
  const std::vector<std::string> merge_args{"-q", "db", "merge", merged.string(), db.string(), other.string()};
  double merge_s = full_run_seconds(merge_args);
  CHECK(check_sound(merged) == 2 * rows);
  int merge_kills = 0;
  for (int attempt = 0; merge_kills < 14 && attempt < 200; ++attempt) {
    remove_database(merged);
    const Outcome o = run_and_kill(merge_args, std::uniform_real_distribution<double>(0, 1.1 * merge_s)(rng));
    if (!o.killed) {
      CHECK(o.exit_code == 0);
      merge_s = o.seconds;  // the range follows the latest whole merge
    }
    if (fs::exists(merged)) CHECK(check_sound(merged) == 2 * rows);
    merge_kills += o.killed;
  }
  remove_database(merged);
  REQUIRE(full_run_seconds(merge_args) > 0);
  CHECK(check_sound(merged) == 2 * rows);
  CHECK(count_merge_leftovers(dir.path()) == 0);  // the killed merges' temporary files were cleared
  CHECK(check_sound(db) == rows);
  CHECK(check_sound(other) == rows);
  INFO("merge: " << merge_kills << " kill points, a whole merge " << merge_s << " s");
  CHECK(merge_kills >= 14);
  kills += merge_kills;

  // CREATE MODEL: 'all' is replaced by alternating selections, so a kill inside the
  // replacing transaction must leave the old model whole; 'women' is created anew.
  auto query = [&](const std::string& sql) { return std::vector<std::string>{"query", db.string(), sql}; };
  double model_s = full_run_seconds(query("CREATE MODEL all_bodies OPTIONS (components = 4) AS SELECT * FROM bodies"));
  int model_kills = 0;
  for (int attempt = 0; model_kills < 14 && attempt < 200; ++attempt) {
    const std::string selection = attempt % 2 ? "WHERE sex = 'M'" : "";
    const bool replaces = attempt % 3 != 2;  // a whole build each time ('women' is built once, then a no-op)
    const Outcome o = run_and_kill(
        query(replaces ? "CREATE OR REPLACE MODEL all_bodies OPTIONS (components = 4) AS SELECT * FROM bodies " + selection
                       : "CREATE MODEL IF NOT EXISTS women OPTIONS (components = 3) AS SELECT * FROM bodies WHERE sex = 'F'"),
        std::uniform_real_distribution<double>(0, 1.1 * model_s)(rng));
    if (!o.killed) CHECK(o.exit_code == 0);
    if (replaces && !o.killed) model_s = o.seconds;
    CHECK(check_sound(db) == rows);  // loads every model
    const store::Connection c = store::open_database(db, false);
    CHECK(c.scalar("SELECT count(*) FROM models WHERE name = 'all_bodies'") == 1);
    const std::int64_t members = static_cast<std::int64_t>(store::load_model(c, "all_bodies").members.size());
    CHECK((members == rows || members == rows / 2));
    CHECK(c.scalar("SELECT count(*) FROM models WHERE name = 'women'") <= 1);
    model_kills += o.killed;
  }
  REQUIRE(full_run_seconds(query("CREATE MODEL IF NOT EXISTS women OPTIONS (components = 3) AS SELECT * FROM bodies WHERE sex = 'F'")) > 0);
  CHECK(scalar_of(db, "SELECT count(*) FROM models WHERE name = 'women'") == 1);
  CHECK(store::load_model(store::open_database(db, false), "women").members.size() == rows / 2);
  INFO("CREATE MODEL: " << model_kills << " kill points, a whole build " << model_s << " s");
  CHECK(model_kills >= 14);
  kills += model_kills;
  CHECK(kills >= 50);
  // The rerun of the whole import finds everything there: nothing added twice.
  REQUIRE(full_run_seconds(import_args) > 0);
  CHECK(check_sound(db) == rows);
}

TEST_CASE("two writers at once: the second waits its turn, a reader never waits, a lock held too long is a clear error",
          "[store][crash][data]") {
  test::TempDir dir;
  for (int b = 0; b < 12; ++b) test::write_drawn_body(dir.path(), "b" + std::to_string(b), 21 + b);
  write_manifest(dir / "a.csv", "a", 40);
  write_manifest(dir / "b.csv", "b", 40);
  const fs::path db = dir / "w.bodydb";
  { store::create_database(db); }

  // Both imports run at once, one subject's transaction at a time each; a reader that would
  // fail at once on a lock (busy timeout 0) reads throughout.
  const auto start_import = [&](const std::string& manifest) {
    const pid_t pid = fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
      silence_output();
      execl(BODYSPACE_CLI_PATH, BODYSPACE_CLI_PATH, "-q", "import", db.c_str(), "--manifest", (dir / manifest).c_str(),
            static_cast<char*>(nullptr));
      _exit(127);
    }
    return pid;
  };
  const pid_t first = start_import("a.csv"), second = start_import("b.csv");
  const int patience = store::busy_timeout_ms();
  store::set_busy_timeout_ms(0);
  store::Connection reader = store::open_database(db, false);
  store::set_busy_timeout_ms(patience);
  int reads = 0, running = 2, status = 0, failures = 0;
  std::int64_t last = 0;
  while (running > 0) {
    reader.exec("BEGIN");
    const std::int64_t subjects = reader.scalar("SELECT count(*) FROM subjects");
    CHECK(reader.scalar("SELECT count(*) FROM bodies") == subjects);
    reader.exec("COMMIT");
    CHECK(subjects >= last);
    last = subjects;
    ++reads;
    for (pid_t pid : {first, second}) {
      const pid_t done = waitpid(pid, &status, WNOHANG);
      if (done == pid) --running, failures += !(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  INFO("reads while both imports ran: " << reads);
  CHECK(failures == 0);
  CHECK(reads > 1);
  CHECK(check_sound(db) == 80);

  // A writer that holds its lock past the other's patience: the other stops with a message
  // that says so, and nothing it did not commit is there.
  {
    store::Connection holder = store::open_database(db, true);
    holder.exec("BEGIN IMMEDIATE");
    setenv("BODYSPACE_BUSY_TIMEOUT_MS", "200", 1);
    write_manifest(dir / "c.csv", "c", 3);
    const auto blocked = test::run_cli("-q import " + db.string() + " --manifest " + (dir / "c.csv").string());
    unsetenv("BODYSPACE_BUSY_TIMEOUT_MS");
    CHECK(blocked.code != 0);
    CHECK_THAT(blocked.output, Contains("w.bodydb") && Contains("another process is writing to this database") &&
                                   Contains("200 ms") && Contains("BODYSPACE_BUSY_TIMEOUT_MS"));
    holder.exec("ROLLBACK");
  }
  CHECK(check_sound(db) == 80);
  // Held briefly, the lock is waited for and the import succeeds.
  {
    store::Connection holder = store::open_database(db, true);
    holder.exec("BEGIN IMMEDIATE");
    std::thread release([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
      holder.exec("ROLLBACK");
    });
    const auto waited = test::run_cli("-q import " + db.string() + " --manifest " + (dir / "c.csv").string());
    release.join();
    CHECK(waited.code == 0);
  }
  CHECK(check_sound(db) == 83);
  setenv("BODYSPACE_BUSY_TIMEOUT_MS", "soon", 1);
  const auto bad = test::run_cli("db info " + db.string());
  unsetenv("BODYSPACE_BUSY_TIMEOUT_MS");
  CHECK(bad.code != 0);
  CHECK_THAT(bad.output, Contains("BODYSPACE_BUSY_TIMEOUT_MS='soon'"));
}
