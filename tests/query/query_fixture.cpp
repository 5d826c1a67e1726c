#include "query_fixture.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <sstream>
#include <stdexcept>

#include "query/shell.h"

namespace bodyspace::test {

namespace {
// Makes the fixture in `dir`: the population imported, and the held-out person's scan.
void make_query_fixture(const std::filesystem::path& dir) {
  const std::string pop = (dir / "pop").string(), database = (dir / "bodies.bodydb").string();
  if (run_cli("-q makehuman -n 20 --seed 5 --no-table -o " + pop).code != 0) throw std::runtime_error("fixture: makehuman failed");
  const auto imported = run_cli("-q import " + database + " --create --manifest " + pop + "/manifest.csv");
  if (imported.code != 0) throw std::runtime_error("fixture: import failed: " + imported.output);
  const std::string held = (dir / "held").string();
  if (run_cli("-q makehuman -n 1 --seed 79 --no-table -o " + held).code != 0) throw std::runtime_error("fixture: makehuman failed");
  const auto scanned = run_cli("-q scan-sim " + held + "/bodies/mh79_0001.ply -o " + (dir / "scan").string());
  if (scanned.code != 0) throw std::runtime_error("fixture: scan-sim failed: " + scanned.output);
}

// An exclusive lock on a file, held for the object's life.
class FileLock {
 public:
  explicit FileLock(const std::filesystem::path& path) : fd_(::open(path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644)) {
    if (fd_ < 0 || ::flock(fd_, LOCK_EX) != 0) throw std::runtime_error("fixture: cannot lock " + path.string());
  }
  ~FileLock() { ::close(fd_); }
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;

 private:
  int fd_;
};

// The fixture is made once for a build of the CLI and copied for each test that asks: making
// it (20 bodies generated and imported, their poses estimated) was most of each of the dozen
// query tests' time, and under the sanitizers more so. The folder is named by the CLI's size and
// time, so a rebuilt CLI makes a new one; a lock orders the tests that ask at once, and a
// fixture left half-made by a killed test is made again.
std::filesystem::path cached_query_fixture() {
  namespace fs = std::filesystem;
  const fs::path cli = BODYSPACE_CLI_PATH;
  const auto stamp = fs::last_write_time(cli).time_since_epoch().count();
  const fs::path root = fs::path(BODYSPACE_BINARY_DIR) / "test-fixtures";
  const fs::path dir = root / ("query-" + std::to_string(fs::file_size(cli)) + "-" + std::to_string(stamp));
  fs::create_directories(root);
  const FileLock lock(dir.string() + ".lock");
  if (!fs::exists(dir / "complete")) {
    fs::remove_all(dir);
    fs::create_directories(dir);
    make_query_fixture(dir);
    write_text(dir / "complete", "");
  }
  return dir;
}
}  // namespace

QueryFixture::QueryFixture(bool with_scan) {
  namespace fs = std::filesystem;
  const fs::path cache = cached_query_fixture();
  for (const char* part : {"pop", "held"}) fs::copy(cache / part, dir_ / part, fs::copy_options::recursive);
  for (const auto& entry : fs::directory_iterator(cache))
    if (entry.path().filename().string().rfind("bodies.bodydb", 0) == 0) fs::copy_file(entry.path(), dir_ / entry.path().filename());
  if (with_scan) fs::copy(cache / "scan", dir_ / "scan", fs::copy_options::recursive);
}

QueryOutput run_query_script(query::Session& session, const std::string& text, query::OutputFormat format,
                             const std::string& source_name) {
  std::ostringstream out, err;
  query::Shell shell(session, format, out, err);
  QueryOutput r;
  r.failed = !shell.run_script(query::Source(text, source_name));
  r.text = out.str() + err.str();
  return r;
}

}  // namespace bodyspace::test
