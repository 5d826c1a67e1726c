#include "common/table.h"

#include <algorithm>
#include <cstdio>

namespace bodyspace {

std::string fixed(double value, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, value);
  return buf;
}

namespace {
// A cell's width on a terminal: its UTF-8 characters ("±", "σ"), not its bytes.
size_t display_width(const std::string& s) {
  return static_cast<size_t>(std::count_if(s.begin(), s.end(), [](char ch) { return (static_cast<unsigned char>(ch) & 0xC0) != 0x80; }));
}
}  // namespace

std::string TextTable::render() const {
  std::vector<size_t> width(header_.size(), 0);
  for (size_t c = 0; c < header_.size(); ++c) width[c] = display_width(header_[c]);
  for (const auto& row : rows_)
    for (size_t c = 0; c < row.size() && c < width.size(); ++c) width[c] = std::max(width[c], display_width(row[c]));
  auto numeric = [](const std::string& s) {
    return !s.empty() && ((s[0] >= '0' && s[0] <= '9') || s[0] == '-' || s[0] == '+' || s[0] == '.');
  };
  std::string out;
  auto emit = [&](const std::vector<std::string>& row, bool is_header) {
    for (size_t c = 0; c < width.size(); ++c) {
      const std::string cell = c < row.size() ? row[c] : "";
      const std::string pad(width[c] - std::min(width[c], display_width(cell)), ' ');
      if (c) out += "  ";
      if (!is_header && numeric(cell)) out += pad + cell;
      else out += cell + (c + 1 < width.size() ? pad : "");
    }
    out += '\n';
  };
  emit(header_, true);
  for (size_t c = 0; c < width.size(); ++c) {
    if (c) out += "  ";
    out += std::string(width[c], '-');
  }
  out += '\n';
  for (const auto& row : rows_) emit(row, false);
  return out;
}

}  // namespace bodyspace
