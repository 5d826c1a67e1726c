// Fits' stored measurements (migration 0004): one row a fit, one column a measurement of
// anthropometry::measurement_columns().
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "store/sqlite.h"

namespace bodyspace::store {

/// Stores (replaces) a fit's measurements, in measurement_columns()' order; NaN is stored as
/// NULL. \throw Error(internal) for the wrong count; Error(database) when the fit is not there.
void save_measurements(Connection& db, std::int64_t fit_id, const std::vector<double>& values);

/// The fits with no stored measurements (every fit when `all`), by template and id.
struct FitsToMeasure {
  std::int64_t template_id = 0;
  std::vector<std::int64_t> fit_ids;
};
std::vector<FitsToMeasure> fits_to_measure(const Connection& db, bool all);

/// How many fits have no stored measurements.
std::int64_t fits_without_measurements(const Connection& db);

}  // namespace bodyspace::store
