#include "query/source.h"

#include <algorithm>

#include "common/errors.h"

namespace bodyspace::query {

Source::Position Source::position(std::size_t offset) const {
  offset = std::min(offset, text_.size());
  Position p;
  for (std::size_t i = 0; i < offset; ++i) {
    if (text_[i] == '\n') {
      ++p.line;
      p.column = 1;
    } else {
      ++p.column;
    }
  }
  return p;
}

SourceLocation Source::location(std::size_t offset) const {
  offset = std::min(offset, text_.size());
  const Position p = position(offset);
  std::size_t start = 0;
  if (offset > 0)
    if (const std::size_t nl = text_.rfind('\n', offset - 1); nl != std::string::npos) start = nl + 1;
  std::size_t stop = text_.find('\n', offset);
  if (stop == std::string::npos) stop = text_.size();
  return {name_, offset, p.line, p.column, text_.substr(start, stop - start)};
}

void throw_at(const Source& source, std::size_t offset, const std::string& message) {
  throw Error(ErrorKind::query, message, source.location(offset));
}

}  // namespace bodyspace::query
