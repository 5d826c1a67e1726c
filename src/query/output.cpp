#include "query/output.h"

#include <cmath>
#include <cstdio>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/errors.h"
#include "query/mesh_value.h"
#include "query/sql_values.h"

namespace bodyspace::query {
namespace {

std::string real_text(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.15g", v);
  std::string s = buf;
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";  // n: nan, inf
  return s;
}

std::string blob_text(std::string_view b) {
  if (is_mesh_value(b)) {
    const MeshHeader h = read_mesh_header(b, "a mesh");
    return "[mesh: " + std::to_string(h.vertex_count) + " vertices]";
  }
  return "[blob: " + std::to_string(b.size()) + " bytes]";
}

class TableSink : public ResultSink {
 public:
  explicit TableSink(std::ostream& out) : out_(out) {}
  void begin(const std::vector<std::string>& columns) override {
    header_ = columns;
    rows_.clear();
    numeric_.assign(columns.size(), true);
  }
  void row(const std::vector<Cell>& cells) override {
    std::vector<std::string> r;
    for (std::size_t i = 0; i < cells.size(); ++i) {
      r.push_back(cell_text(cells[i], true));
      if (cells[i].type != Cell::integer && cells[i].type != Cell::real && cells[i].type != Cell::null) numeric_[i] = false;
    }
    rows_.push_back(std::move(r));
  }
  void end() override {
    if (header_.empty()) return;
    std::vector<std::size_t> width(header_.size());
    for (std::size_t c = 0; c < header_.size(); ++c) width[c] = header_[c].size();
    for (const auto& r : rows_)
      for (std::size_t c = 0; c < r.size(); ++c) width[c] = std::max(width[c], r[c].size());
    auto rule = [&] {
      std::string s = "+";
      for (auto w : width) s += std::string(w + 2, '-') + "+";
      out_ << s << "\n";
    };
    auto line = [&](const std::vector<std::string>& r, bool header) {
      std::string s = "|";
      for (std::size_t c = 0; c < width.size(); ++c) {
        const std::string pad(width[c] - r[c].size(), ' ');
        s += " " + (!header && numeric_[c] ? pad + r[c] : r[c] + pad) + " |";
      }
      out_ << s << "\n";
    };
    rule();
    line(header_, true);
    rule();
    for (const auto& r : rows_) line(r, false);
    if (!rows_.empty()) rule();
    out_.flush();
  }

 private:
  std::ostream& out_;
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
  std::vector<bool> numeric_;
};

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

class CsvSink : public ResultSink {
 public:
  explicit CsvSink(std::ostream& out) : out_(out) {}
  void begin(const std::vector<std::string>& columns) override {
    for (std::size_t i = 0; i < columns.size(); ++i) out_ << (i ? "," : "") << csv_field(columns[i]);
    out_ << "\n";
  }
  void row(const std::vector<Cell>& cells) override {
    for (std::size_t i = 0; i < cells.size(); ++i) out_ << (i ? "," : "") << csv_field(cell_text(cells[i], false));
    out_ << "\n";
  }
  void end() override { out_.flush(); }

 private:
  std::ostream& out_;
};

class JsonSink : public ResultSink {
 public:
  explicit JsonSink(std::ostream& out) : out_(out) {}
  void begin(const std::vector<std::string>& columns) override {
    columns_ = columns;
    rows_ = 0;
    out_ << "[";
  }
  void row(const std::vector<Cell>& cells) override {
    nlohmann::ordered_json o = nlohmann::ordered_json::object();
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const Cell& c = cells[i];
      auto& slot = o[columns_[i]];
      switch (c.type) {
        case Cell::null: slot = nullptr; break;
        case Cell::integer: slot = c.i; break;
        case Cell::real: slot = std::isfinite(c.r) ? nlohmann::ordered_json(c.r) : nlohmann::ordered_json(nullptr); break;
        case Cell::text: slot = std::string(c.bytes); break;
        case Cell::blob: slot = blob_text(c.bytes); break;
      }
    }
    out_ << (rows_++ ? ",\n" : "\n") << o.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
  }
  void end() override {
    out_ << (rows_ ? "\n]\n" : "]\n");
    out_.flush();
  }

 private:
  std::ostream& out_;
  std::vector<std::string> columns_;
  std::int64_t rows_ = 0;
};

}  // namespace

OutputFormat parse_output_format(const std::string& name) {
  if (name == "table") return OutputFormat::table;
  if (name == "csv") return OutputFormat::csv;
  if (name == "json") return OutputFormat::json;
  throw_usage("unknown output format '" + name + "' (table, csv or json)");
}

std::string to_string(OutputFormat f) {
  switch (f) {
    case OutputFormat::table: return "table";
    case OutputFormat::csv: return "csv";
    case OutputFormat::json: return "json";
  }
  return "?";
}

std::string cell_text(const Cell& c, bool null_as_word) {
  switch (c.type) {
    case Cell::null: return null_as_word ? "NULL" : "";
    case Cell::integer: return std::to_string(c.i);
    case Cell::real: return real_text(c.r);
    case Cell::text: return std::string(c.bytes);
    case Cell::blob: return blob_text(c.bytes);
  }
  return "";
}

std::unique_ptr<ResultSink> make_sink(OutputFormat format, std::ostream& out) {
  switch (format) {
    case OutputFormat::table: return std::make_unique<TableSink>(out);
    case OutputFormat::csv: return std::make_unique<CsvSink>(out);
    case OutputFormat::json: return std::make_unique<JsonSink>(out);
  }
  throw_internal("make_sink");
}

}  // namespace bodyspace::query
