// The data-driven query tests: tests/queries/*.test, in the spirit of SQLite's sqllogictest.
//
// A file is a list of records separated by blank lines; '#' lines are comments.
//   query table|csv|json [tolerance=T]
//                            a script (statements, dot commands); after '----', exactly
//                            what it prints, except that with a tolerance, numbers in CSV
//                            fields may differ from those written by up to T (absolute)
//   error                    a script that must fail; after '----', lines that must appear
//                            in its output, in that order
//   contains table|csv|json   a script that must succeed; after '----', lines that must
//                            appear in its output, in that order (for query plans)
//   statement ok             a script that must succeed (its output is not checked)
//   statement error          a script that must fail; after an optional '----', lines that
//                            must appear in its output, in that order
//   files DIR                after '----', the names of the files in DIR, sorted
//   missing PATH             PATH must not exist
//   limits NAME=VALUE ...    reopens the session with limits (max_seconds, max_rows,
//                            max_synthesize)
// A file whose first line is '# requires: scan' gets the fixture's virtual scan; one with a
// line '# database: unchanged' must leave the database's bytes (file and WAL) and the
// fixture folder's file names exactly as they were (the hostile queries).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>

#include "common/file_util.h"
#include "query_fixture.h"

using namespace bodyspace;

namespace {

struct Record {
  int line = 0;
  std::string directive;
  std::vector<std::string> input, expected;
};

// Whether `got` matches `want` field by field (CSV), numbers within `tolerance`.
bool same_within(const std::string& got, const std::string& want, double tolerance) {
  auto fields = [](const std::string& line) {
    std::vector<std::string> out(1);
    for (char c : line) {
      if (c == ',') out.emplace_back();
      else out.back() += c;
    }
    return out;
  };
  const auto g = fields(got), w = fields(want);
  if (g.size() != w.size()) return false;
  for (size_t i = 0; i < g.size(); ++i) {
    if (g[i] == w[i]) continue;
    char* end_g = nullptr;
    char* end_w = nullptr;
    const double a = std::strtod(g[i].c_str(), &end_g), b = std::strtod(w[i].c_str(), &end_w);
    if (g[i].empty() || w[i].empty() || *end_g != '\0' || *end_w != '\0' || !(std::abs(a - b) <= tolerance)) return false;
  }
  return true;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::vector<Record> parse_records(const std::string& text) {
  std::vector<Record> out;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  Record cur;
  bool in_expected = false;
  auto flush = [&] {
    if (!cur.directive.empty()) out.push_back(cur);
    cur = Record{};
    in_expected = false;
  };
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) {
      flush();
      continue;
    }
    if (cur.directive.empty()) {
      if (line[0] == '#') continue;
      cur.directive = line;
      cur.line = number;
      continue;
    }
    if (line == "----" && !in_expected) {
      in_expected = true;
      continue;
    }
    (in_expected ? cur.expected : cur.input).push_back(line);
  }
  flush();
  return out;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

// Everything a statement could have changed: the database's bytes and the files beside it.
std::string fixture_state(const std::filesystem::path& dir, const std::filesystem::path& db) {
  std::string state;
  for (const char* suffix : {"", "-wal"}) {
    const std::filesystem::path p = db.string() + suffix;
    state += std::to_string(std::hash<std::string>{}(std::filesystem::exists(p) ? read_file(p) : std::string())) + "\n";
  }
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir))
    // (A reader may create an empty WAL file; its bytes are compared above.)
    if (e.path().filename() != db.filename().string() + "-shm" && e.path().filename() != db.filename().string() + "-wal")
      names.push_back(e.path().lexically_relative(dir).string());
  std::sort(names.begin(), names.end());
  return state + joined(names);
}

void run_file(const std::string& name) {
  const std::filesystem::path file = std::filesystem::path(BODYSPACE_SOURCE_DIR) / "tests" / "queries" / name;
  const std::string text = read_file(file);
  const bool scan = text.rfind("# requires: scan", 0) == 0;
  test::QueryFixture fixture(scan);
  query::SessionOptions options;
  options.base_dir = fixture.dir();
  const bool unchanged = text.find("\n# database: unchanged\n") != std::string::npos;
  const std::string before = fixture_state(fixture.dir(), fixture.database());
  auto session = std::make_unique<query::Session>(fixture.database(), options);
  int records = 0;
  for (const Record& r : parse_records(text)) {
    ++records;
    INFO(name << ":" << r.line << ": " << r.directive << "\n" << joined(r.input));
    const std::string script = joined(r.input);
    std::istringstream words(r.directive);
    std::string kind, arg;
    words >> kind >> arg;
    if (kind == "query") {
      const auto got = test::run_query_script(*session, script, query::parse_output_format(arg));
      CHECK_FALSE(got.failed);
      std::string option;
      if (words >> option) {
        REQUIRE(option.rfind("tolerance=", 0) == 0);
        REQUIRE(arg == "csv");
        const double tolerance = std::stod(option.substr(10));
        const auto got_lines = lines_of(got.text);
        INFO("got:\n" << got.text);
        REQUIRE(got_lines.size() == r.expected.size());
        for (size_t i = 0; i < got_lines.size(); ++i) CHECK(same_within(got_lines[i], r.expected[i], tolerance));
      } else {
        CHECK(got.text == joined(r.expected));
      }
    } else if (kind == "error" || kind == "contains" || (kind == "statement" && arg == "error")) {
      const auto got = test::run_query_script(*session, script, kind == "error" ? query::OutputFormat::csv : query::parse_output_format(arg));
      CHECK(got.failed == (kind != "contains"));
      std::size_t at = 0;
      for (const auto& want : r.expected) {
        INFO("expected line: " << want << "\nin:\n" << got.text);
        const auto found = got.text.find(want, at);
        CHECK(found != std::string::npos);
        if (found != std::string::npos) at = found + want.size();
      }
    } else if (kind == "statement") {
      if (arg != "ok") FAIL("'statement' takes ok or error, not '" << arg << "'");
      const auto got = test::run_query_script(*session, script, query::OutputFormat::csv);
      INFO(got.text);
      CHECK_FALSE(got.failed);
    } else if (kind == "files") {
      std::vector<std::string> names;
      if (std::filesystem::exists(fixture.dir() / arg))
        for (const auto& e : std::filesystem::directory_iterator(fixture.dir() / arg)) names.push_back(e.path().filename().string());
      std::sort(names.begin(), names.end());
      CHECK(joined(names) == joined(r.expected));
    } else if (kind == "missing") {
      CHECK_FALSE(std::filesystem::exists(fixture.dir() / arg));
    } else if (kind == "limits") {
      query::SessionOptions o = options;
      std::string setting = arg;
      do {
        const auto eq = setting.find('=');
        REQUIRE(eq != std::string::npos);
        const std::string key = setting.substr(0, eq);
        const double v = std::stod(setting.substr(eq + 1));
        if (key == "max_seconds") o.max_seconds = v;
        else if (key == "max_rows") o.max_rows = static_cast<std::int64_t>(v);
        else if (key == "max_synthesize") o.max_synthesize = static_cast<std::int64_t>(v);
        else FAIL("unknown limit " << key);
      } while (words >> setting);
      session.reset();
      session = std::make_unique<query::Session>(fixture.database(), o);
    } else {
      FAIL("unknown directive '" << r.directive << "'");
    }
  }
  if (unchanged) {
    session.reset();
    INFO(name << ": " << records << " records; the database or the files beside it changed");
    CHECK(fixture_state(fixture.dir(), fixture.database()) == before);
  }
}

// One test case a file, so that ctest runs them side by side.
const char* const kFiles[] = {"catalogue.test", "functions.test", "models.test", "synthesis.test",
                              "fitting.test",   "export.test",    "safety.test", "shell.test"};

}  // namespace

TEST_CASE("query files: every tests/queries/*.test is listed here", "[query]") {
  std::vector<std::string> found;
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(BODYSPACE_SOURCE_DIR) / "tests" / "queries"))
    if (e.path().extension() == ".test") found.push_back(e.path().filename().string());
  std::sort(found.begin(), found.end());
  std::vector<std::string> listed(std::begin(kFiles), std::end(kFiles));
  std::sort(listed.begin(), listed.end());
  CHECK(found == listed);
}

TEST_CASE("query file: catalogue.test", "[query]") { run_file("catalogue.test"); }
TEST_CASE("query file: functions.test", "[query]") { run_file("functions.test"); }
TEST_CASE("query file: models.test", "[query]") { run_file("models.test"); }
TEST_CASE("query file: synthesis.test", "[query]") { run_file("synthesis.test"); }
TEST_CASE("query file: fitting.test", "[query]") { run_file("fitting.test"); }
TEST_CASE("query file: export.test", "[query]") { run_file("export.test"); }
TEST_CASE("query file: safety.test", "[query]") { run_file("safety.test"); }
TEST_CASE("query file: shell.test", "[query]") { run_file("shell.test"); }
