// A statement once planned: what it will do, step by step (EXPLAIN prints that), and doing it.
// The engine runs every statement as parse -> plan -> execute; planning compiles what the
// statement runs (so a statement that cannot run fails before anything happens) and looks up
// what it depends on (a model's existence, the folder EXPORT writes into).
#pragma once
#include <string>
#include <vector>

#include "query/session.h"

namespace bodyspace::query {

class Plan {
 public:
  virtual ~Plan() = default;
  /// The steps, a line each, as EXPLAIN shows them (SQLite's query plan indented under the
  /// step that reads).
  virtual std::vector<std::string> describe() const = 0;
  /// Runs the statement, its rows to `sink`. Called at most once.
  virtual void execute(ResultSink& sink) = 0;
};

}  // namespace bodyspace::query
