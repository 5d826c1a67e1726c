#include "store/manifest.h"

#include <charconv>
#include <cmath>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "common/errors.h"
#include "common/file_util.h"
#include "common/table.h"
#include "common/text.h"

namespace bodyspace::store {
namespace {
std::string trim(std::string_view s) {
  size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t' || s[b] == '\r')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r')) --e;
  return std::string(s.substr(b, e - b));
}

std::optional<double> number(const std::string& s) {
  double v = 0;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || p != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

// Free attributes keep numbers as numbers, the rest as text.
nlohmann::json attribute_value(const std::string& s) {
  if (const auto v = number(s)) return *v;
  return s;
}
}  // namespace

Shard parse_shard(std::string_view text) {
  Shard s;
  const size_t slash = text.find('/');
  auto part = [&](std::string_view t, int& v) {
    const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    return ec == std::errc() && p == t.data() + t.size();
  };
  if (slash == std::string_view::npos || !part(text.substr(0, slash), s.index) || !part(text.substr(slash + 1), s.count) ||
      s.count < 1 || s.index < 1 || s.index > s.count)
    throw_usage("shard '" + std::string(text) + "': expected I/N with 1 <= I <= N (e.g. 2/8, the second of eight)");
  return s;
}

std::pair<size_t, size_t> shard_rows(size_t rows, Shard s) {
  const auto at = [&](int k) { return rows * static_cast<size_t>(k) / static_cast<size_t>(s.count); };
  return {at(s.index - 1), at(s.index)};
}

std::vector<std::string> split_csv_line(std::string_view line, const std::string& where) {
  std::vector<std::string> out;
  std::string field;
  bool quoted = false, was_quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"') {
        if (i + 1 < line.size() && line[i + 1] == '"') {
          field += '"';
          ++i;
        } else {
          quoted = false;
        }
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = was_quoted = true;
    } else if (c == ',') {
      out.push_back(was_quoted ? field : trim(field));
      field.clear();
      was_quoted = false;
    } else {
      field += c;
    }
  }
  if (quoted) throw_input((where.empty() ? std::string() : where + ": ") + "a quoted field is not closed");
  out.push_back(was_quoted ? field : trim(field));
  return out;
}

namespace {
// The header's column names, each also entered in `column` with its index. \throw
// Error(input) at `where` for a header that is not UTF-8, names a column twice or not at all,
// or lacks a column every import needs: the whole file is unusable then.
std::vector<std::string> manifest_header(std::string_view raw, const std::string& where,
                                         std::map<std::string, size_t>& column) {
  if (!valid_utf8(raw)) throw_input(where + ": the header is not valid UTF-8 text");
  std::vector<std::string> header = split_csv_line(raw, where);
  for (size_t i = 0; i < header.size(); ++i) {
    if (header[i].empty()) throw_input(where + ": column " + std::to_string(i + 1) + " of the header has no name");
    if (!column.emplace(header[i], i).second) throw_input(where + ": column '" + header[i] + "' appears twice");
  }
  for (const char* c : {"subject", "sex", "age_years", "height_m", "weight_kg"})
    if (!column.count(c)) throw_input(where + ": the header lacks the required column '" + std::string(c) + "'");
  const bool fitted = column.count("fitted"), scan = column.count("scan");
  if (!fitted && !scan) throw_input(where + ": the header needs a 'fitted' column, or a 'scan' column (with 'markers', or a model)");
  if (column.count("markers") && !scan) throw_input(where + ": a 'markers' column needs a 'scan' column");
  return header;
}

// One data row's fields by column name, and the first problem found with them: a bad row
// is kept with one reason (the first), not thrown, so that the rest of the manifest imports.
class ManifestFields {
 public:
  ManifestFields(const std::vector<std::string>& fields, const std::map<std::string, size_t>& column)
      : fields_(fields), column_(column) {}

  // The field of column `name` ("" when the header or the row lacks it).
  std::string get(const std::string& name) const {
    const auto it = column_.find(name);
    return it == column_.end() || it->second >= fields_.size() ? std::string() : fields_[it->second];
  }
  // Records why the row cannot be imported, unless an earlier reason was recorded.
  void bad(const std::string& why) {
    if (error_.empty()) error_ = why;
  }
  // Column `name` as a number within lo..hi (in `unit`) into `out`; otherwise a reason.
  void measure(const char* name, double lo, double hi, const char* unit, double& out) {
    const std::string v = get(name);
    const auto x = number(v);
    if (!x) bad(std::string(name) + " '" + v + "' is not a number");
    else if (*x < lo || *x > hi)
      bad(std::string(name) + " " + v + " lies outside " + fixed(lo, 1) + ".." + fixed(hi, 1) + " " + unit);
    else out = *x;
  }
  // Column `name` as a path, relative ones under `base`; none when the field is empty.
  std::optional<std::filesystem::path> file(const char* name, const std::filesystem::path& base) const {
    const std::string v = get(name);
    if (v.empty()) return std::nullopt;
    std::filesystem::path p(v);
    return p.is_relative() ? base / p : p;
  }
  const std::string& error() const { return error_; }

 private:
  const std::vector<std::string>& fields_;
  const std::map<std::string, size_t>& column_;
  std::string error_;
};

// The subject's sex, age, height, weight and ethnicity from the row.
void read_demographics(ManifestFields& f, SubjectRecord& s) {
  const std::string sex = f.get("sex");
  if (sex == "F" || sex == "f" || sex == "female") s.sex = 'F';
  else if (sex == "M" || sex == "m" || sex == "male") s.sex = 'M';
  else f.bad("sex '" + sex + "' is not F or M");
  f.measure("age_years", 0, 120, "years", s.age_years);
  f.measure("height_m", 0.4, 2.6, "m", s.height_m);
  f.measure("weight_kg", 2, 400, "kg", s.weight_kg);
  if (const std::string e = f.get("ethnicity"); !e.empty()) s.ethnicity = e;
}

// What the row imports: a fitted body, or a scan (with markers, a model or both).
void read_body_sources(ManifestFields& f, const std::filesystem::path& base, ManifestRow& row) {
  row.fitted = f.file("fitted", base);
  row.scan = f.file("scan", base);
  row.markers = f.file("markers", base);
  row.model = f.get("model");
  if (!row.fitted && !row.scan) f.bad("neither a fitted body nor a scan");
  if (row.fitted && row.scan) f.bad("both a fitted body and a scan: give one");
  if (row.markers && !row.scan) f.bad("markers without a scan");
}

// The free attributes (every column bodyspace does not know, where the row fills it) as a
// JSON object's text; "{}" and a reason when they cannot be JSON.
std::string free_attributes_json(const std::vector<std::string>& header, const std::vector<std::string>& fields,
                                 ManifestFields& f) {
  nlohmann::json attributes = nlohmann::json::object();
  static const std::set<std::string> known = {"subject", "sex", "age_years", "height_m", "weight_kg", "ethnicity",
                                              "fitted", "scan", "markers", "model"};
  for (size_t i = 0; i < header.size() && i < fields.size(); ++i)
    if (!known.count(header[i]) && !fields[i].empty()) attributes[header[i]] = attribute_value(fields[i]);
  try {
    return attributes.dump();
  } catch (const nlohmann::json::exception& e) {
    f.bad(std::string("the attributes cannot be JSON: ") + e.what());
    return "{}";
  }
}

// One data row, checked: what is wrong with it is kept in its `error`, never thrown.
ManifestRow manifest_row(std::string_view raw, int line_no, const std::vector<std::string>& header,
                         const std::map<std::string, size_t>& column, const std::filesystem::path& base) {
  ManifestRow row;
  row.line = line_no;
  std::vector<std::string> fields;
  try {
    fields = split_csv_line(raw, "");  // the row's failure is printed with its file and line
  } catch (const Error& e) {
    row.error = e.what();
    return row;
  }
  ManifestFields f(fields, column);
  row.subject = f.get("subject");
  for (std::size_t i = 0; i < fields.size(); ++i)
    if (!valid_utf8(fields[i])) f.bad("field " + std::to_string(i + 1) + " is not valid UTF-8 text");
  if (!valid_utf8(row.subject)) row.subject = "(not UTF-8)";
  if (fields.size() != header.size())
    f.bad(std::to_string(fields.size()) + " fields, the header has " + std::to_string(header.size()));
  row.record.external_id = row.subject;
  if (row.record.external_id.empty()) f.bad("no subject id");
  read_demographics(f, row.record);
  read_body_sources(f, base, row);
  row.record.attributes_json = free_attributes_json(header, fields, f);
  row.error = f.error();
  return row;
}
}  // namespace

Manifest read_manifest(const std::filesystem::path& path) { return parse_manifest(read_file(path), path); }

Manifest parse_manifest(std::string_view text, const std::filesystem::path& path) {
  Manifest m;
  m.path = path;
  const std::string src = path.string();
  const std::filesystem::path base = path.parent_path();
  std::vector<std::string> header;
  std::map<std::string, size_t> column;
  for_each_line(text, [&](std::string_view raw, int line_no) {
    const std::string where = src + ":" + std::to_string(line_no);
    if (trim(raw).empty() || trim(raw)[0] == '#') return;
    if (header.empty()) {
      header = manifest_header(raw, where, column);
      return;
    }
    m.rows.push_back(manifest_row(raw, line_no, header, column, base));
  });
  if (header.empty()) throw_input(src + ": an empty manifest (a CSV header is expected)");
  return m;
}

}  // namespace bodyspace::store
