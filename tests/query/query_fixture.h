// The database the query tests and the query guide run against: 20 MakeHuman bodies
// (seed 5) imported as fitted bodies, and, when asked for, a virtual scan of a 21st person (a man of 1.759 m)
// (scan/scan.ply, scan/markers.csv) for the fitting functions.
#pragma once
#include <filesystem>
#include <string>

#include "helpers.h"
#include "query/output.h"
#include "query/session.h"

namespace bodyspace::test {

class QueryFixture {
 public:
  explicit QueryFixture(bool with_scan);
  const std::filesystem::path& dir() const { return dir_.path(); }
  std::filesystem::path database() const { return dir_ / "bodies.bodydb"; }

 private:
  TempDir dir_;
};

/// What a statement or script printed (results, then errors), and whether it failed.
struct QueryOutput {
  std::string text;
  bool failed = false;
};
/// Runs `text` as a script (statements and dot commands) in `format`.
/// `source_name` is what errors call the text.
QueryOutput run_query_script(query::Session& session, const std::string& text, query::OutputFormat format,
                             const std::string& source_name = "<test>");

}  // namespace bodyspace::test
