// Plain-text tables for terminal output: columns padded to their widest cell.
#pragma once
#include <string>
#include <vector>

namespace bodyspace {

class TextTable {
 public:
  explicit TextTable(std::vector<std::string> header) : header_(std::move(header)) {}
  /// \pre row.size() == header size
  void add_row(std::vector<std::string> row) { rows_.push_back(std::move(row)); }
  /// Header, a rule of dashes, then the rows; numbers (cells starting with a digit,
  /// '-' or '.') are right-aligned, text left-aligned.
  std::string render() const;

 private:
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

/// `value` with `digits` decimals (fixed notation).
std::string fixed(double value, int digits);

}  // namespace bodyspace
