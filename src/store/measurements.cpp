#include "store/measurements.h"

#include <cmath>
#include <map>
#include <string>

#include "common/errors.h"

namespace bodyspace::store {

void save_measurements(Connection& db, std::int64_t fit_id, const std::vector<std::string>& columns, const std::vector<double>& values) {
  if (values.size() != columns.size()) throw_internal("save_measurements: " + std::to_string(values.size()) + " values");
  // The column names are the program's own (the measurement set's), never a user's.
  std::string names = "fit_id", marks = "?";
  for (const auto& c : columns) names += ", " + c, marks += ", ?";
  Statement st = db.prepare("INSERT OR REPLACE INTO fit_measurements (" + names + ") VALUES (" + marks + ")");
  st.bind(1, fit_id);
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (std::isfinite(values[i])) st.bind(static_cast<int>(i) + 2, values[i]);
    else st.bind_null(static_cast<int>(i) + 2);
  }
  st.run("storing the measurements of fit " + std::to_string(fit_id));
}

std::vector<FitsToMeasure> fits_to_measure(const Connection& db, bool all) {
  Statement st = db.prepare(all ? "SELECT template_id, id FROM fits ORDER BY template_id, id"
                                : "SELECT f.template_id, f.id FROM fits f LEFT JOIN fit_measurements m ON m.fit_id = f.id "
                                  "WHERE m.fit_id IS NULL ORDER BY f.template_id, f.id");
  std::vector<FitsToMeasure> out;
  while (st.step()) {
    if (out.empty() || out.back().template_id != st.int64(0)) out.push_back({st.int64(0), {}});
    out.back().fit_ids.push_back(st.int64(1));
  }
  return out;
}

std::int64_t fits_without_measurements(const Connection& db) {
  return db.scalar("SELECT count(*) FROM fits f LEFT JOIN fit_measurements m ON m.fit_id = f.id WHERE m.fit_id IS NULL");
}

}  // namespace bodyspace::store
