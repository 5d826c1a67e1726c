#include "common/errors.h"

namespace bodyspace {

std::string_view to_string(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::usage:
      return "usage";
    case ErrorKind::input:
      return "input";
    case ErrorKind::data:
      return "data";
    case ErrorKind::database:
      return "database";
    case ErrorKind::query:
      return "query";
    case ErrorKind::internal:
      return "internal";
  }
  return "internal";
}

int exit_code(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::usage:
      return 2;
    case ErrorKind::internal:
      return 70;
    default:
      return 1;
  }
}

std::string caret_lines(const SourceLocation& at) {
  std::string pad;
  for (int i = 1; i < at.column && static_cast<std::size_t>(i - 1) < at.line_text.size(); ++i)
    pad += at.line_text[static_cast<std::size_t>(i - 1)] == '\t' ? '\t' : ' ';
  return "  " + at.line_text + "\n  " + pad + "^";
}

std::string describe(const Error& e) {
  std::string out = e.what();
  if (e.location()) out += "\n" + caret_lines(*e.location());
  return out;
}

void throw_usage(const std::string& message) { throw Error(ErrorKind::usage, message); }
void throw_input(const std::string& message) { throw Error(ErrorKind::input, message); }
void throw_data(const std::string& message) { throw Error(ErrorKind::data, message); }
void throw_internal(const std::string& message) { throw Error(ErrorKind::internal, message); }

}  // namespace bodyspace
