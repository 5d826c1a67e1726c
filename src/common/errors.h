// The project's one exception type: every failure a user can see is a bodyspace::Error.
#pragma once
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace bodyspace {

/// What went wrong, coarsely; the CLI maps kinds to exit codes.
enum class ErrorKind {
  usage,     ///< the command line or an option value is wrong
  input,     ///< a file the user gave is malformed (names file and line/element)
  data,      ///< project or asset data is missing or inconsistent (e.g. MakeHuman folder)
  database,  ///< the shape database refused or is corrupt
  query,     ///< a query failed to parse or plan (carries a source location)
  internal,  ///< a bug: an invariant did not hold
};

/// Name of a kind as printed in messages ("input", "data", ...).
std::string_view to_string(ErrorKind kind);

/// Exit status the CLI uses for an error of this kind (usage 2, others 1, internal 70).
int exit_code(ErrorKind kind);

/// Where in a text (a query, a statement file) an error is: data, so that whoever shows the
/// error draws the line and the caret (caret_lines) in its own way.
struct SourceLocation {
  std::string source;        ///< the text's name: "<argument>", "<stdin>", a file path
  std::size_t offset = 0;    ///< byte offset into the text
  int line = 1, column = 1;  ///< 1-based; columns count bytes
  std::string line_text;     ///< the whole line the offset is on
};

/// "  <the line>\n  <spaces>^": the line and a caret under the column (tabs kept).
std::string caret_lines(const SourceLocation& at);

/// The exception thrown by every module. The message names the file, line, element,
/// record or id at fault; it does not repeat the kind. Query errors also carry their
/// location: what() then starts "SOURCE:LINE:COL: ", without the caret.
class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& message) : std::runtime_error(message), kind_(kind), message_(message) {}
  Error(ErrorKind kind, const std::string& message, SourceLocation at)
      : std::runtime_error(at.source + ":" + std::to_string(at.line) + ":" + std::to_string(at.column) + ": " +
                           message),
        kind_(kind),
        location_(std::move(at)),
        message_(message) {}
  ErrorKind kind() const noexcept { return kind_; }
  const std::optional<SourceLocation>& location() const noexcept { return location_; }
  /// The message without its location.
  const std::string& message() const noexcept { return message_; }

 private:
  ErrorKind kind_;
  std::optional<SourceLocation> location_;
  std::string message_;
};

/// How a program shows an error: what() and, for an error with a location, its caret lines.
std::string describe(const Error& e);

/// Shorthands that read well at the throw site.
[[noreturn]] void throw_usage(const std::string& message);
[[noreturn]] void throw_input(const std::string& message);
[[noreturn]] void throw_data(const std::string& message);
[[noreturn]] void throw_internal(const std::string& message);

}  // namespace bodyspace
