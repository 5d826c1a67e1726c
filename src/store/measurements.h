// Fits' stored measurements (migrations 0004 and 0005): one row a fit, one column a measurement
// (anthropometry::measurement_columns() names them; the schema has them).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "store/sqlite.h"

namespace bodyspace::store {

/// Stores (replaces) a fit's measurements, values[i] in columns[i]; NaN is stored as NULL.
/// \throw Error(internal) for counts that differ; Error(database) when the fit or a column is not there.
void save_measurements(Connection& db, std::int64_t fit_id, const std::vector<std::string>& columns, const std::vector<double>& values);

/// The fits with no stored measurements (every fit when `all`), by template and id.
struct FitsToMeasure {
  std::int64_t template_id = 0;
  std::vector<std::int64_t> fit_ids;
};
std::vector<FitsToMeasure> fits_to_measure(const Connection& db, bool all);

/// How many fits have no stored measurements.
std::int64_t fits_without_measurements(const Connection& db);

}  // namespace bodyspace::store
