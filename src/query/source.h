// Query text with its origin, so that every error can point at line:column with a caret
// under the spot, as compilers do.
#pragma once
#include <cstddef>
#include <string>

#include "common/errors.h"

namespace bodyspace::query {

class Source {
 public:
  /// `name`: where the text came from ("<argument>", "<stdin>", a file path).
  Source(std::string text, std::string name) : text_(std::move(text)), name_(std::move(name)) {}
  const std::string& text() const { return text_; }
  const std::string& name() const { return name_; }

  struct Position {
    int line = 1, column = 1;  ///< 1-based; columns count bytes
  };
  Position position(std::size_t offset) const;
  /// The offset's place as an error carries it: name, line, column and the line's text.
  SourceLocation location(std::size_t offset) const;

 private:
  std::string text_, name_;
};

/// Error(query) with the message and Source::location(offset).
[[noreturn]] void throw_at(const Source& source, std::size_t offset, const std::string& message);

}  // namespace bodyspace::query
