#include "app/sizing.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include <nlohmann/json.hpp>

#include "anthropometry/definitions.h"
#include "anthropometry/stored_measurements.h"
#include "common/errors.h"
#include "common/parallel.h"
#include "common/table.h"
#include "model/synthesis.h"
#include "store/catalogue.h"
#include "store/models.h"

namespace bodyspace::app {
namespace {

std::string band_name(double lo, double hi) { return fixed(lo, 0) + "-" + fixed(hi, 0); }

}  // namespace

double percentile_of(std::vector<double>& values, double p) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const double at = p / 100 * static_cast<double>(values.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(at));
  const std::size_t above = std::min(below + 1, values.size() - 1);
  return values[below] + (at - static_cast<double>(below)) * (values[above] - values[below]);
}

SizingTable sizing_table(const store::Connection& db, const SizingOptions& o) {
  for (std::size_t i = 1; i < o.age_bands.size(); ++i)
    if (!(o.age_bands[i] > o.age_bands[i - 1])) throw_usage("the age bands' edges must increase (" + fixed(o.age_bands[i - 1], 0) + ", " + fixed(o.age_bands[i], 0) + ")");
  if (o.calibrated && !o.model.empty())
    throw_usage("--calibrated calibrates the stored measurements; a synthesized population's are taken on its bodies (give one of --calibrated and --model)");
  if (o.model.empty() && o.age_bands.size() < 2) throw_usage("give at least two age band edges");
  for (double p : o.percentiles)
    if (!(p >= 0 && p <= 100)) throw_usage("percentile " + fixed(p, 1) + " is outside 0..100");
  SizingTable t;
  t.percentiles = o.percentiles;
  const auto& defs = anthropometry::default_definitions();
  if (o.measurements.empty())
    for (const auto& d : defs) t.measurements.push_back(d.name);
  else
    for (const auto& n : o.measurements) {
      // A name given twice (or by an alias and its name) is one measurement, counted once.
      const std::string& name = anthropometry::find_definition(defs, n).name;
      if (std::find(t.measurements.begin(), t.measurements.end(), name) == t.measurements.end()) t.measurements.push_back(name);
    }
  // Values a measurement a group, in metres.
  std::map<std::string, std::map<std::string, std::vector<double>>> values;  // group -> measurement -> values
  std::map<std::string, std::int64_t> people;
  if (o.model.empty()) {
    for (const char* sex : {"F", "M"})
      for (std::size_t b = 0; b + 1 < o.age_bands.size(); ++b) t.groups.push_back(std::string(sex) + " " + band_name(o.age_bands[b], o.age_bands[b + 1]));
    // The stored columns (the program's names), read; no mesh is decoded.
    std::string sql = "SELECT sex, age_years";
    for (const auto& m : t.measurements) sql += ", " + m + "_m";
    store::Statement st = db.prepare(sql + (o.calibrated ? " FROM calibrated_bodies" : " FROM bodies") +
                                     " WHERE sex IN ('F', 'M') AND age_years IS NOT NULL");
    while (st.step()) {
      const double age = st.real(1);
      const auto band = std::upper_bound(o.age_bands.begin(), o.age_bands.end(), age) - o.age_bands.begin();
      if (band == 0 || band == static_cast<long>(o.age_bands.size())) continue;  // outside the bands
      const std::string group = st.text(0) + " " + band_name(o.age_bands[static_cast<std::size_t>(band - 1)], o.age_bands[static_cast<std::size_t>(band)]);
      ++people[group];
      for (std::size_t i = 0; i < t.measurements.size(); ++i)
        if (!st.is_null(static_cast<int>(i) + 2)) values[group][t.measurements[i]].push_back(st.real(static_cast<int>(i) + 2));
    }
  } else {
    // A synthesized population: the model's random people, each measured (on every core).
    const store::StoredModel m = store::load_model(db, o.model);
    const store::TemplateRecord tr = store::load_template(db, m.template_id);
    const anthropometry::StoredMeasurements measuring(tr.triangles, static_cast<int>(tr.rest_positions.rows()), tr.landmarks);
    model::SynthesisOptions so;
    so.count = static_cast<int>(o.count);
    so.seed = o.seed;
    const Eigen::MatrixXd weights = model::sample_weights(m.model, so);
    std::vector<std::vector<double>> measured(static_cast<std::size_t>(weights.rows()));
    parallel_for(weights.rows(), 0, [&](std::int64_t i, int) {
      measured[static_cast<std::size_t>(i)] = measuring.take(m.model.body(weights.row(i).transpose()));
    });
    // The population's sex, where the model's members share one.
    std::string sex = "all";
    {
      const std::string ids = nlohmann::json(m.members).dump();
      store::Statement st = db.prepare("SELECT min(s.sex), max(s.sex) FROM fits f JOIN subjects s ON s.id = f.subject_id "
                                       "WHERE f.id IN (SELECT value FROM json_each(?))");
      st.bind(1, ids);
      if (st.step() && !st.is_null(0) && st.text(0) == st.text(1)) sex = st.text(0);
    }
    const std::string group = sex + " all";
    t.groups.push_back(group);
    people[group] = weights.rows();
    for (const auto& row : measured)
      for (const auto& name : t.measurements)
        if (const double v = row[anthropometry::measurement_column_index(name + "_m")]; std::isfinite(v)) values[group][name].push_back(v);
  }
  for (const auto& name : t.measurements)
    for (const auto& group : t.groups) {
      SizingRow r;
      r.measurement = name;
      r.sex = group.substr(0, group.find(' '));
      r.band = group.substr(group.find(' ') + 1);
      r.people = people[group];
      auto& v = values[group][name];
      for (double p : o.percentiles) r.values.push_back(percentile_of(v, p));
      t.rows.push_back(std::move(r));
    }
  return t;
}

}  // namespace bodyspace::app
