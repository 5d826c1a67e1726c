// Reading the arguments SQLite hands to the query functions, with errors that say which
// function and which argument; and the one value that carries named arguments.
#pragma once
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

struct sqlite3_value;
struct sqlite3_context;

namespace bodyspace::query {

/// A copy of an SQL value (arguments outlive the call that gave them to a table function).
struct SqlValue {
  enum Type { null, integer, real, text, blob } type = null;
  std::int64_t i = 0;
  double r = 0;
  std::string s;  ///< text or blob bytes

  static SqlValue from(sqlite3_value* v);
  /// "NULL", "an integer", "a real", "text", "a mesh", "named arguments", "a blob".
  std::string type_name() const;
  bool is_number() const { return type == integer || type == real; }
  double number() const { return type == integer ? static_cast<double>(i) : r; }
};

/// The name of an SQLite value's type, as SqlValue::type_name gives it.
std::string type_name(sqlite3_value* v);

/// Named arguments (`name => value`) travel as one blob: "BSNA" and a JSON object.
bool is_named_arguments(std::string_view bytes);
/// \throw Error(usage) when the bytes are not such a blob.
std::map<std::string, SqlValue> decode_named_arguments(std::string_view bytes);
std::string encode_named_arguments(const std::vector<std::pair<std::string, SqlValue>>& args);

/// A function's arguments: positional ones, then the named ones (if the last is such a blob).
struct Arguments {
  std::vector<SqlValue> positional;
  std::map<std::string, SqlValue> named;
};
Arguments split_arguments(std::vector<SqlValue> values);

/// Number or text argument `index` (0-based) of `function`; "argument N" in errors is 1-based.
double number_argument(const std::string& function, const Arguments& a, std::size_t index);
std::string text_argument(const std::string& function, const Arguments& a, std::size_t index);
/// A named argument's number, or `fallback` when it is absent.
double named_number(const std::string& function, const Arguments& a, const std::string& name, double fallback);
/// \throw Error(usage) naming the first named argument not in `allowed`.
void check_named(const std::string& function, const Arguments& a, const std::vector<std::string>& allowed);

}  // namespace bodyspace::query
