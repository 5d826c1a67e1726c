#include "query_fixture.h"

#include <sstream>
#include <stdexcept>

#include "query/shell.h"

namespace bodyspace::test {

QueryFixture::QueryFixture(bool with_scan) {
  const std::string pop = (dir_ / "pop").string();
  if (run_cli("-q makehuman -n 20 --seed 5 --no-table -o " + pop).code != 0) throw std::runtime_error("fixture: makehuman failed");
  const auto imported = run_cli("-q import " + database().string() + " --create --manifest " + pop + "/manifest.csv");
  if (imported.code != 0) throw std::runtime_error("fixture: import failed: " + imported.output);
  if (with_scan) {
    const std::string held = (dir_ / "held").string();
    if (run_cli("-q makehuman -n 1 --seed 79 --no-table -o " + held).code != 0) throw std::runtime_error("fixture: makehuman failed");
    const auto scanned = run_cli("-q scan-sim " + held + "/bodies/mh79_0001.ply -o " + (dir_ / "scan").string());
    if (scanned.code != 0) throw std::runtime_error("fixture: scan-sim failed: " + scanned.output);
  }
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
