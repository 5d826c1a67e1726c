// The project's one exception type: every failure a user can see is a bodyspace::Error.
#pragma once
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

/// The exception thrown by every module. The message names the file, line, element,
/// record or id at fault; it does not repeat the kind.
class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& message) : std::runtime_error(message), kind_(kind) {}
  ErrorKind kind() const noexcept { return kind_; }

 private:
  ErrorKind kind_;
};

/// Shorthands that read well at the throw site.
[[noreturn]] void throw_usage(const std::string& message);
[[noreturn]] void throw_input(const std::string& message);
[[noreturn]] void throw_data(const std::string& message);
[[noreturn]] void throw_internal(const std::string& message);

}  // namespace bodyspace
