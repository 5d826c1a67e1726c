// The query language's tokens, in SQLite's lexical conventions (identifiers bare or quoted
// with "", [] or ``, strings in '' with '' as the escape, numbers, blobs x'..', parameters,
// -- and /* */ comments), plus `=>` for named arguments. Tokens keep their byte range in
// the source so that statements can be cut out of it exactly and errors can point.
#pragma once
#include <string>
#include <vector>

#include "query/source.h"

namespace bodyspace::query {

enum class TokenKind { identifier, string, number, blob, parameter, symbol, arrow, semicolon };

struct Token {
  TokenKind kind;
  std::size_t begin = 0, end = 0;  ///< byte range in the source
  std::string value;               ///< identifiers unquoted, strings unescaped, symbols as written
  bool quoted = false;             ///< an identifier in quotes (never a keyword)

  /// A bare identifier equal to `keyword`, ignoring case.
  bool is_keyword(const char* keyword) const;
  bool is_symbol(const char* s) const { return kind == TokenKind::symbol && value == s; }
};

/// The tokens of source[begin, end). \throw Error(query) at an unterminated string, quoted
/// identifier or comment, or a character that starts no token.
std::vector<Token> tokenize(const Source& source, std::size_t begin, std::size_t end);

/// One piece of a script: an SQL statement (without its ';') or a dot command line.
struct ScriptPiece {
  enum Kind { statement, dot_command } kind;
  std::size_t begin = 0, end = 0;
};
/// Splits a script at top-level semicolons; a line starting with '.' between statements is
/// a dot command (as in the sqlite3 shell). Empty statements are dropped.
std::vector<ScriptPiece> split_script(const Source& source);

}  // namespace bodyspace::query
