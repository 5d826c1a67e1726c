// The scale of a national survey (issue 17), through the real program: a model of 60
// MakeHuman women, `populate` of N synthesized women from it (default 10,000), then on all of
// them `model build -k 50` (automatic: randomized and streamed past 2000 bodies), a stored-
// column aggregate, a stored-measurement aggregate, `avg(stature(mesh))` (decoding every fit),
// `db check` and `db merge` (a cluster run's merge job). Each command
// runs as a child process; its wall time and peak memory (from wait4) are printed.
// Also: the randomized method against the exact one on the first 2000 (--compare).
// Usage: bench_survey [--count N] [--dir DIR] [--keep] [--compare] [--no-build (skip the model build)]
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

using namespace std::chrono;

namespace {
struct Run {
  double seconds = 0;
  double peak_mb = 0;
  int code = 0;
};

// Runs `bodyspace ARGS...` (the binary beside this one) with output to `log`.
Run run(const std::filesystem::path& program, const std::vector<std::string>& args, const std::filesystem::path& log) {
  std::fflush(stdout);  // or the child's copy of the buffer prints it again
  const auto t0 = steady_clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> argv;
    std::string p = program.string();
    argv.push_back(p.data());
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    if (!std::freopen(log.c_str(), "a", stdout) || !std::freopen(log.c_str(), "a", stderr)) std::_Exit(127);
    ::execv(p.c_str(), argv.data());
    std::_Exit(127);
  }
  int status = 0;
  struct rusage usage {};
  ::wait4(pid, &status, 0, &usage);
  Run r;
  r.seconds = duration<double>(steady_clock::now() - t0).count();
  r.peak_mb = static_cast<double>(usage.ru_maxrss) / 1024.0;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128;
  return r;
}

void report(const char* what, const Run& r) {
  std::printf("%-58s %8.2f s  peak %7.0f MB%s\n", what, r.seconds, r.peak_mb, r.code ? "  FAILED (see the log)" : "");
  std::fflush(stdout);
}
}  // namespace

int main(int argc, char** argv) {
  long count = 10000;
  std::filesystem::path dir = std::filesystem::temp_directory_path() / ("bodyspace-bench-survey-" + std::to_string(::getpid()));
  bool keep = false, compare = false, build = true;
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--count") && a + 1 < argc) count = std::atol(argv[++a]);
    else if (!std::strcmp(argv[a], "--dir") && a + 1 < argc) dir = argv[++a];
    else if (!std::strcmp(argv[a], "--keep")) keep = true;
    else if (!std::strcmp(argv[a], "--compare")) compare = true;
    else if (!std::strcmp(argv[a], "--no-build")) build = false;
    else {
      std::fprintf(stderr, "usage: bench_survey [--count N] [--dir DIR] [--keep] [--compare] [--no-build]\n");
      return 2;
    }
  }
  const std::filesystem::path program = std::filesystem::canonical("/proc/self/exe").parent_path() / "bodyspace";
  std::filesystem::create_directories(dir);
  const std::filesystem::path log = dir / "log.txt", db = dir / "survey.bodydb";
  for (const char* s : {"", "-wal", "-shm"}) std::filesystem::remove(db.string() + s);
  std::printf("bench_survey: %ld people, in %s (commands' output in %s)\n", count, dir.c_str(), log.c_str());
  const std::string d = db.string();
  report("makehuman: 60 women (setup)", run(program, {"-q", "makehuman", "-n", "60", "--seed", "17", "--sex", "F", "--no-table", "-o", (dir / "pop").string()}, log));
  report("import them (setup)", run(program, {"-q", "import", d, "--create", "--manifest", (dir / "pop" / "manifest.csv").string()}, log));
  report("model build women -k 30 (setup)", run(program, {"-q", "model", "build", d, "women", "-k", "30", "--features", "height,weight"}, log));
  const std::string n = std::to_string(count);
  report(("populate " + n + " people").c_str(), run(program, {"-q", "populate", d, "--model", "women", "--count", n, "--seed", "1"}, log));
  if (build)
    report(("model build -k 50 of " + std::to_string(count + 60) + " bodies (automatic)").c_str(),
           run(program, {"-q", "model", "build", d, "survey", "-k", "50", "--features", "height,weight"}, log));
  report("query: count and mean height_m by sex (stored columns)",
         run(program, {"query", d, "SELECT sex, count(*), avg(height_m), avg(weight_kg) FROM bodies GROUP BY sex", "--format", "csv"}, log));
  report("query: girths by sex of a stature band (stored measurements)",
         run(program, {"query", d,
                       "SELECT sex, count(*), avg(chest_girth_m), avg(waist_girth_m), avg(hip_girth_m) FROM bodies "
                       "WHERE stature_m BETWEEN 1.55 AND 1.75 GROUP BY sex",
                       "--format", "csv"},
             log));
  report("query: avg(stature(mesh)) over all (decoding every fit)",
         run(program, {"query", d, "SELECT count(*), avg(stature(mesh)) FROM bodies", "--format", "csv", "--max-seconds", "0"}, log));
  report("  the same, decoded in the query's thread only",
         run(program, {"query", d, "SELECT count(*), avg(stature(mesh)) FROM bodies", "--format", "csv", "--max-seconds", "0",
                       "--decode-threads", "0"},
             log));
  report("db check", run(program, {"db", "check", d}, log));
  // What a cluster run's merge job does, for every fit of the survey.
  const std::string merged = (dir / "merged.bodydb").string();
  for (const char* s : {"", "-wal", "-shm"}) std::filesystem::remove(merged + s);
  report("db merge of the whole survey into a new file", run(program, {"-q", "db", "merge", merged, d}, log));
  for (const char* s : {"", "-wal", "-shm"}) std::filesystem::remove(merged + s);
  if (compare) {
    report("model build -k 50 of the first 2000, exact (--pca gram)",
           run(program, {"-q", "model", "build", d, "exact2000", "-k", "50", "--pca", "gram", "--where", "subject_id <= 2000", "--features", ""}, log));
    report("model build -k 50 of the first 2000, randomized",
           run(program, {"-q", "model", "build", d, "rand2000", "-k", "50", "--pca", "randomized", "--where", "subject_id <= 2000", "--features", ""}, log));
    run(program, {"query", d,
                  "SELECT max(abs(b.sigma_mm / a.sigma_mm - 1)) AS worst_sigma_ratio_30 FROM components('exact2000') a JOIN "
                  "components('rand2000') b USING (component) WHERE component <= 30",
                  "--format", "csv"},
        log);
  }
  std::printf("database: %.1f MB (%.1f KB a body)\n", static_cast<double>(std::filesystem::file_size(db)) / 1048576,
              static_cast<double>(std::filesystem::file_size(db)) / 1024 / static_cast<double>(count + 60));
  if (!keep) {
    for (const char* s : {"", "-wal", "-shm"}) std::filesystem::remove(db.string() + s);
    std::filesystem::remove_all(dir / "pop");
  }
  return 0;
}
