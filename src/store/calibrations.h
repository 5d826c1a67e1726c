// Measurement calibrations stored in a database (migration 0008, `bodyspace calibrate`): each
// calibration's provenance and report, and the bias in force for each measurement, which the
// calibrated_bodies view takes off the stored measurements.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "store/sqlite.h"

namespace bodyspace::store {

/// One measurement's bias (stored minus reference), from `people` people.
struct MeasurementBias {
  std::string column;  ///< fit_measurements' column, e.g. "waist_girth_m"
  double bias_m = 0, ci95_half_m = 0, sd_m = 0;
  std::int64_t people = 0;
};

struct CalibrationRecord {
  std::int64_t id = 0;
  std::string reference_path, reference_hash, created_at;
  std::int64_t people = 0, held_out = 0;
  std::string report = "{}";  ///< JSON: what `calibrate` printed, per measurement
  std::vector<MeasurementBias> biases;
};

/// Stores a calibration and makes its biases the ones in force, in one transaction: a
/// measurement it does not calibrate is no longer calibrated. Returns its id.
/// \throw Error(database) as writing does (nothing is then stored).
std::int64_t save_calibration(Connection& db, const CalibrationRecord& record);

/// The calibration in force (the biases with the newest calibration's provenance), or nothing.
std::optional<CalibrationRecord> load_calibration(const Connection& db);

/// Removes every bias in force (the calibrations' history stays). Returns how many there were.
int clear_calibration(Connection& db);

}  // namespace bodyspace::store
