#include "query_fixture.h"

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

}  // namespace

QueryFixture::QueryFixture(bool with_scan) {
  namespace fs = std::filesystem;
  // Made once a build (cached_fixture): most of each of the dozen query tests' time was making it.
  const fs::path cache = cached_fixture("query", make_query_fixture);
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
