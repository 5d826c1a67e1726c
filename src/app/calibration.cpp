#include "app/calibration.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <map>

#include <nlohmann/json.hpp>

#include "anthropometry/definitions.h"
#include "common/errors.h"
#include "common/file_util.h"
#include "common/hash.h"
#include "common/text.h"
#include "store/calibrations.h"
#include "store/manifest.h"

namespace bodyspace::app {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string trimmed(std::string_view s) {
  size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t')) --e;
  return std::string(s.substr(b, e - b));
}

// A reference column's unit, from its name's last part: metres a unit.
struct Unit {
  std::string_view suffix, name;
  double metres;
};
constexpr Unit kUnits[] = {{"_mm", "millimetres", 0.001}, {"_cm", "centimetres", 0.01}, {"_m", "metres", 1.0}};

// No measurement of the set is under 5 cm (a wrist's girth is 15) or over 3 m on any adult:
// a value outside is in another unit than its column says.
constexpr double kSmallestMetres = 0.05, kLargestMetres = 3.0;

}  // namespace

ReferenceTable parse_reference(std::string_view text, const std::filesystem::path& path) {
  ReferenceTable t;
  t.path = path;
  t.hash = fnv1a64_hex(text);
  const std::string file = path.string();
  const auto& set = anthropometry::default_definitions();
  std::vector<const Unit*> units;  // each measurement column's
  std::vector<std::string>& headers = t.headers;
  std::map<std::string, int, std::less<>> subject_line;
  bool header_seen = false;
  // A spreadsheet's CSV often starts with a UTF-8 byte order mark.
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  for_each_line(text, [&](std::string_view raw, int line) {
    if (trimmed(raw).empty()) return;
    const std::string where = file + ":" + std::to_string(line);
    std::vector<std::string> fields = store::split_csv_line(raw, where);
    for (auto& f : fields) f = trimmed(f);
    if (!header_seen) {
      header_seen = true;
      if (fields.empty() || fields[0] != "subject")
        throw_input(where + ": the header's first column must be 'subject' (the subject's id as imported), then one column a measurement");
      for (size_t c = 1; c < fields.size(); ++c) {
        const std::string& h = fields[c];
        const Unit* unit = nullptr;
        for (const Unit& u : kUnits)
          if (h.size() > u.suffix.size() && h.compare(h.size() - u.suffix.size(), u.suffix.size(), u.suffix) == 0) {
            unit = &u;
            break;
          }
        if (!unit)
          throw_input(where + ": column " + std::to_string(c + 1) + " ('" + h +
                      "') gives no unit: name it <measurement>_mm, _cm or _m (e.g. waist_girth_mm)");
        const std::string base = h.substr(0, h.size() - unit->suffix.size());
        std::string name;
        try {
          name = anthropometry::find_definition(set, base).name;
        } catch (const Error& e) {
          throw_input(where + ": column " + std::to_string(c + 1) + ": " + e.what());
        }
        if (std::find(t.measurements.begin(), t.measurements.end(), name) != t.measurements.end())
          throw_input(where + ": column " + std::to_string(c + 1) + " ('" + h + "') gives " + name + " a second time");
        t.measurements.push_back(name);
        t.headers.push_back(h);
        units.push_back(unit);
      }
      if (t.measurements.empty()) throw_input(where + ": the header names no measurement (subject,waist_girth_mm,...)");
      return;
    }
    if (fields.size() != t.measurements.size() + 1)
      throw_input(where + ": " + std::to_string(fields.size()) + " fields, the header has " +
                  std::to_string(t.measurements.size() + 1));
    ReferencePerson p;
    p.line = line;
    p.subject = fields[0];
    if (p.subject.empty()) throw_input(where + ": no subject");
    if (const auto seen = subject_line.find(p.subject); seen != subject_line.end())
      throw_input(where + ": subject '" + p.subject + "' is given a second time (first on line " + std::to_string(seen->second) + ")");
    subject_line.emplace(p.subject, line);
    p.values_m.assign(t.measurements.size(), kNaN);
    for (size_t c = 0; c < t.measurements.size(); ++c) {
      const std::string& f = fields[c + 1];
      if (f.empty()) continue;
      double v = 0;
      const auto [end, ec] = std::from_chars(f.data(), f.data() + f.size(), v);
      if (ec != std::errc() || end != f.data() + f.size() || !std::isfinite(v))
        throw_input(where + ": " + headers[c] + " is not a number");
      const double m = v * units[c]->metres;
      if (m < kSmallestMetres || m > kLargestMetres)
        throw_input(where + ": " + headers[c] + " is not a body's " + t.measurements[c] + " in " +
                    std::string(units[c]->name) +
                    " (it would be under 5 cm or over 3 m): is the column's unit right?");
      p.values_m[c] = m;
    }
    t.people.push_back(std::move(p));
  });
  if (!header_seen) throw_input(file + ": empty (expected a header: subject,waist_girth_mm,...)");
  if (t.people.empty()) throw_input(file + ": a header but no people");
  return t;
}

ReferenceTable read_reference(const std::filesystem::path& path) { return parse_reference(read_file(path), path); }

namespace {

// The stored measurements of the reference's people, column for column of the reference.
std::vector<std::vector<double>> stored_values(const store::Connection& db, const ReferenceTable& ref) {
  std::string columns;
  for (const auto& m : ref.measurements) columns += ", " + m + "_m";
  // Whether the fit has a row of measurements at all: a NULL column is one not taken.
  store::Statement st = db.prepare("SELECT b.fit_id, EXISTS (SELECT 1 FROM fit_measurements WHERE fit_id = b.fit_id)" + columns +
                                   " FROM bodies b WHERE b.subject = ?");
  std::vector<std::vector<double>> out;
  std::vector<std::string> unknown, unmeasured;
  int first_bad_line = 0;
  for (const ReferencePerson& p : ref.people) {
    st.reset();
    st.bind(1, p.subject);
    std::vector<double> v(ref.measurements.size(), kNaN);
    if (!st.step("reading the stored measurements of '" + p.subject + "'")) {
      if (!first_bad_line) first_bad_line = p.line;
      unknown.push_back("'" + p.subject + "' (line " + std::to_string(p.line) + ")");
    } else if (st.int64(1) == 0) {
      if (!first_bad_line) first_bad_line = p.line;
      unmeasured.push_back("'" + p.subject + "' (fit " + std::to_string(st.int64(0)) + ")");
    } else {
      for (size_t c = 0; c < v.size(); ++c) v[c] = st.is_null(static_cast<int>(c) + 2) ? kNaN : st.real(static_cast<int>(c) + 2);
    }
    out.push_back(std::move(v));
  }
  auto listed = [](const std::vector<std::string>& names) {
    std::string s;
    for (size_t i = 0; i < names.size() && i < 5; ++i) s += (i ? ", " : "") + names[i];
    if (names.size() > 5) s += " and " + std::to_string(names.size() - 5) + " more";
    return s;
  };
  const std::string where = ref.path.string() + ":" + std::to_string(first_bad_line);
  if (!unknown.empty())
    throw_input(where + ": " + std::to_string(unknown.size()) + " of the reference's subjects " + (unknown.size() == 1 ? "is" : "are") +
                " not in " + db.path().string() + (unknown.size() == 1 ? " (or has no fit): " : " (or have no fit): ") + listed(unknown));
  if (!unmeasured.empty())
    throw_input(where + ": " + std::to_string(unmeasured.size()) + " of the reference's subjects " +
                (unmeasured.size() == 1 ? "has" : "have") + " no stored measurements: " +
                listed(unmeasured) + "; run `bodyspace db measure " + db.path().string() + "` first");
  return out;
}

// A person's place in the held-out order: FNV-1a of the seed and the id, then SplitMix64's
// finaliser, so that ids that differ in their last characters (mh31_0001, mh31_0002) land
// far apart (FNV-1a alone keeps them in one run of the order).
std::uint64_t spread_key(std::uint64_t seed, const std::string& subject) {
  std::uint64_t z = std::stoull(fnv1a64_hex(std::to_string(seed) + ":" + subject), nullptr, 16);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// A reference value that is not the stored one's order: less than half or more than twice it.
void require_same_order(const ReferenceTable& ref, const ReferencePerson& p, size_t column, double stored) {
  const double r = p.values_m[column];
  if (!std::isfinite(r) || !std::isfinite(stored) || (r >= 0.5 * stored && r <= 2 * stored)) return;
  throw_input(ref.path.string() + ":" + std::to_string(p.line) + ": column " + std::to_string(column + 2) + " (" + ref.headers[column] +
              ") is " + (r < stored ? "less than half" : "more than twice") + " the stored " + ref.measurements[column] +
              " of subject '" + p.subject + "': is the column's unit right?");
}

nlohmann::json agreement_json(const anthropometry::Agreement& a, double allowance) {
  return {{"people", a.people}, {"mean_m", a.mean_m}, {"sd_m", a.sd_m}, {"ci95_half_m", a.ci95_half_m},
          {"mean_abs_m", a.mean_abs_m}, {"within", a.within(allowance)}};
}

}  // namespace

std::string CalibrationReport::json() const {
  nlohmann::json j = {{"people", people}, {"calibration_people", calibration_people}, {"held_out_people", held_out_people}};
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& m : measurements) {
    nlohmann::json r = {{"measurement", m.name}, {"iso_class", std::string(anthropometry::to_string(m.iso))},
                        {"allowance_m", m.allowance_m}, {"bias_m", m.calibration.mean_m}, {"applied", m.applied},
                        {"calibration", agreement_json(m.calibration, m.allowance_m)}};
    if (m.held_out_before) r["held_out_before"] = agreement_json(*m.held_out_before, m.allowance_m);
    if (m.held_out_after) r["held_out_after"] = agreement_json(*m.held_out_after, m.allowance_m);
    rows.push_back(r);
  }
  j["measurements"] = rows;
  return j.dump();
}

CalibrationReport calibrate(store::Connection& db, const ReferenceTable& ref, const CalibrationOptions& o) {
  if (!(o.hold_out >= 0 && o.hold_out < 1)) throw_usage("--hold-out must be at least 0 and under 1");
  const std::vector<std::vector<double>> stored = stored_values(db, ref);
  const auto n = ref.people.size();
  // Held out: the people first in the order of a seeded hash of their ids, so that the choice
  // depends on who they are, not on the file's order, and another seed chooses others.
  std::vector<size_t> order(n);
  for (size_t i = 0; i < n; ++i) order[i] = i;
  std::vector<std::uint64_t> keys(n);
  for (size_t i = 0; i < n; ++i) keys[i] = spread_key(o.seed, ref.people[i].subject);
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return keys[a] < keys[b]; });
  const auto held = static_cast<size_t>(std::lround(o.hold_out * static_cast<double>(n)));
  std::vector<bool> is_held(n, false);
  for (size_t k = 0; k < held; ++k) is_held[order[k]] = true;

  CalibrationReport report;
  report.people = static_cast<int>(n);
  report.held_out_people = static_cast<int>(held);
  report.calibration_people = static_cast<int>(n - held);
  const auto& set = anthropometry::default_definitions();
  for (const auto& d : set) {
    const auto at = std::find(ref.measurements.begin(), ref.measurements.end(), d.name);
    if (at == ref.measurements.end()) continue;
    const auto c = static_cast<size_t>(at - ref.measurements.begin());
    std::vector<double> fit_part, held_part;
    for (size_t i = 0; i < n; ++i) {
      const double s = stored[i][c], r = ref.people[i].values_m[c];
      require_same_order(ref, ref.people[i], c, s);
      if (!std::isfinite(s) || !std::isfinite(r)) continue;
      (is_held[i] ? held_part : fit_part).push_back(s - r);
    }
    if (static_cast<int>(fit_part.size()) < kMinCalibrationPeople)
      throw_data(ref.path.string() + ": " + d.name + " is known both ways for " + std::to_string(fit_part.size()) +
                 " of the people it is calibrated on; a bias needs at least " + std::to_string(kMinCalibrationPeople) +
                 " (give more people, a smaller --hold-out, or leave the column out)");
    CalibratedMeasurement m;
    m.name = d.name;
    m.column = d.name + "_m";
    m.iso = anthropometry::iso_class(d);
    m.allowance_m = anthropometry::iso_allowance_m(m.iso);
    m.calibration = anthropometry::agreement(fit_part);
    m.applied = std::abs(m.calibration.mean_m) > m.calibration.ci95_half_m;
    if (held_part.size() >= 2) {
      m.held_out_before = anthropometry::agreement(held_part);
      for (double& x : held_part) x -= m.applied_bias_m();
      m.held_out_after = anthropometry::agreement(held_part);
    }
    report.measurements.push_back(std::move(m));
  }
  if (o.dry_run) return report;
  store::CalibrationRecord record;
  record.reference_path = std::filesystem::absolute(ref.path).lexically_normal().string();
  record.reference_hash = ref.hash;
  record.people = report.calibration_people;
  record.held_out = report.held_out_people;
  record.report = report.json();
  for (const auto& m : report.measurements)
    if (m.applied)
      record.biases.push_back({m.column, m.calibration.mean_m, m.calibration.ci95_half_m, m.calibration.sd_m, m.calibration.people});
  report.id = store::save_calibration(db, record);
  return report;
}

}  // namespace bodyspace::app
