// Line-by-line reading of text held in memory, with 1-based line numbers for messages.
#pragma once
#include <string_view>

namespace bodyspace {

/// Calls `f(line, line_no)` for every line of `text`: lines end at '\n' (a trailing '\r'
/// is dropped), numbers start at 1, and a last line without '\n' counts too.
template <typename F>
void for_each_line(std::string_view text, F&& f) {
  size_t at = 0;
  int line_no = 0;
  while (at < text.size()) {
    size_t end = text.find('\n', at);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(at, end - at);
    at = end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    f(line, line_no);
  }
}

}  // namespace bodyspace
