// The query engine: one database, its read-only connection with the body functions, table
// functions and the `mesh` column registered, and the statements run one at a time.
//
// Safety: user text reaches SQLite only through its compiler, one statement at a time (a
// tail after the statement is an error); SQL runs on a read-only connection under an
// authorizer that allows reads only (no ATTACH, no PRAGMA writes, no load_extension), with
// a time limit and a row limit. CREATE MODEL and DROP MODEL write through a separate
// connection, in one transaction, with the values bound as parameters.
#pragma once
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "query/parser.h"
#include "query/source.h"

namespace bodyspace::query {

struct SessionOptions {
  std::filesystem::path base_dir = ".";  ///< where relative file names in statements are found
  double max_seconds = 300;              ///< per statement (0: none)
  std::int64_t max_rows = 0;             ///< per statement's result (0: none)
  std::int64_t max_synthesize = 1000000; ///< bodies one synthesize() call may make
  int decode_threads = -1;               ///< threads decoding fits ahead of a query (-1: one fewer than the cores)
};

/// One cell of a result row; text and blob views are valid during ResultSink::row.
struct Cell {
  enum Type { null, integer, real, text, blob } type = null;
  std::int64_t i = 0;
  double r = 0;
  std::string_view bytes;
};

class ResultSink {
 public:
  virtual ~ResultSink() = default;
  virtual void begin(const std::vector<std::string>& columns) = 0;
  virtual void row(const std::vector<Cell>& cells) = 0;
  virtual void end() = 0;
};

class Session {
 public:
  /// \throw Error(database) when the file is not a bodyspace database of this version.
  Session(const std::filesystem::path& database, SessionOptions options = {});
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  /// Runs the statement source[begin, end) (no ';'), its rows to `sink`.
  /// \throw Error(query) with line:column and a caret, or the error of the step that failed.
  void run(const Source& source, std::size_t begin, std::size_t end, ResultSink& sink);

  const std::filesystem::path& path() const;
  const SessionOptions& options() const;

  /// The schema as the sqlite3 shell's .schema shows it (of one table or view, or all).
  std::string schema(const std::string& name = {}) const;
  /// Tables and views of the catalogue, and the table functions.
  std::vector<std::string> tables() const;

  /// The engine's inside (session_impl.h), named here so that the plans of each kind of
  /// statement (plan.h) can be written in files of their own.
  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace bodyspace::query
