// The statements of the query language, parsed from tokens into a small AST with source
// positions. Plain SQL stays SQL: it is cut out of the source, with named arguments
// (`name => value`) rewritten into the one extra argument SQLite can pass
// (`_named_args('name', value, ...)`), and keeps a map back to the source so that SQLite's
// error offsets point at the user's text.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "model/shape_model.h"
#include "query/lexer.h"
#include "store/sqlite.h"

namespace bodyspace::query {

/// SQL text for SQLite, with where each part came from in the source.
class SqlText {
 public:
  const std::string& sql() const { return sql_; }
  /// The source offset of a byte of sql() (SQLite's error offset -> the user's text).
  std::size_t source_offset(std::size_t sql_offset) const;
  std::size_t source_begin() const { return segments_.empty() ? 0 : segments_.front().source; }

  /// Appends text that stands for the source at `source` (copied or written anew).
  void append(const std::string& text, std::size_t source, bool copied);
  void append(const SqlText& other);

 private:
  struct Segment {
    std::size_t sql, source, length;
    bool copied;  ///< offsets inside a copied segment map one to one
  };
  std::string sql_;
  std::vector<Segment> segments_;
};

struct CreateModel {
  std::string name;
  std::size_t name_at = 0;
  bool or_replace = false, if_not_exists = false;
  std::optional<int> components;
  std::optional<double> variance;
  bool unposed = true;  ///< OPTIONS (pose = 'as fitted') keeps the bodies as fitted
  /// OPTIONS (pca = 'gram' | 'randomized' | 'automatic', oversampling = p, power_iterations = q, seed = s)
  model::PcaMethod pca_method = model::PcaMethod::automatic;
  int oversampling = 10, power_iterations = 3;
  std::uint64_t seed = 1;
  struct Feature {
    std::string text;  ///< as written (the feature's name in the model)
    SqlText sql;
  };
  std::vector<Feature> features;
  SqlText select;
  std::string select_text;  ///< as written (the model's recorded selection)
};

struct DropModel {
  std::string name;
  std::size_t name_at = 0;
  bool if_exists = false;
};

struct ExportBodies {
  SqlText select;
  std::string folder;
  std::size_t folder_at = 0;
  std::string format = "ply";
  bool overwrite = false;
};

struct ParsedStatement {
  enum Kind { sql, create_model, drop_model, export_bodies } kind = sql;
  bool explain = false;
  std::size_t begin = 0, end = 0;  ///< the statement's range in the source
  SqlText text;                    ///< kind == sql
  CreateModel create;
  DropModel drop;
  ExportBodies exported;
};

/// Parses source[begin, end) (one statement, no ';'). \throw Error(query) at the spot.
ParsedStatement parse_statement(const Source& source, std::size_t begin, std::size_t end);

/// SQL from the tokens [first, last) of `tokens`, named arguments rewritten.
SqlText rewrite_sql(const Source& source, const std::vector<Token>& tokens, std::size_t first, std::size_t last);

/// The SQL string literal for `text` and the SQL quoted identifier for `name` (store's: the
/// one quoting of the project).
using store::sql_identifier;
using store::sql_string;

}  // namespace bodyspace::query
