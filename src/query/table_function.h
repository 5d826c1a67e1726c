// Table-valued functions (`SELECT ... FROM synthesize('m', 100)`) as SQLite eponymous
// virtual tables: the glue between SQLite's xBestIndex/xFilter protocol and a C++ interface
// that opens a stream of rows for given arguments. Rows are made one at a time, so a query
// over 10,000 synthesized bodies never holds more than a small block of them.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "query/sql_values.h"

struct sqlite3;
struct sqlite3_context;

namespace bodyspace::query {

/// The rows of one call.
class RowSource {
 public:
  virtual ~RowSource() = default;
  /// Moves to the next row (the first, on the first call); false when there is none.
  virtual bool next() = 0;
  /// Column `i` of the current row, through sqlite3_result_*.
  virtual void column(sqlite3_context* ctx, int i) = 0;
};

class TableFunction {
 public:
  virtual ~TableFunction() = default;
  virtual std::string name() const = 0;
  /// Output columns as declared ("mesh BLOB", ...).
  virtual std::vector<std::string> columns() const = 0;
  /// Positional parameter names, in order; the first `required()` must be given.
  virtual std::vector<std::string> parameters() const = 0;
  virtual std::size_t required() const = 0;
  /// \throw Error for bad arguments (the message reaches the user).
  virtual std::unique_ptr<RowSource> open(const Arguments& args) = 0;

  /// "synthesize(model, count [, seed])" for errors.
  std::string signature() const;
};

/// Registers `f` as an eponymous virtual table of its name. \pre f outlives the connection.
void register_table_function(sqlite3* db, TableFunction& f);

/// Result helpers for RowSource::column.
void result_mesh(sqlite3_context* ctx, std::int64_t template_id, const double* xyz, std::size_t vertex_count);
void result_text(sqlite3_context* ctx, const std::string& text);
/// A JSON array of numbers (6 significant digits).
std::string json_numbers(const double* values, std::size_t count);

}  // namespace bodyspace::query
