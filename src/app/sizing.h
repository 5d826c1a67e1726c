// Sizing tables: percentiles of every measurement by sex and age band, what an apparel
// engineer reads first. Over a database's bodies (their stored measurements, no mesh
// decoded) or over a population synthesized from a model (each body measured).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "store/sqlite.h"

namespace bodyspace::app {

struct SizingOptions {
  std::vector<double> age_bands = {18, 30, 45, 60, 80};  ///< band edges, years: [18, 30), [30, 45), ...
  std::vector<double> percentiles = {5, 50, 95};
  std::vector<std::string> measurements;  ///< names or aliases; empty: the whole set
  bool calibrated = false;  ///< the stored measurements less the calibration's biases (calibrated_bodies)
  // Synthesized instead (model non-empty): count bodies of the model, seeded.
  std::string model;
  std::int64_t count = 1000;
  std::uint64_t seed = 1;
};

/// One group's percentiles of one measurement.
struct SizingRow {
  std::string measurement;
  std::string sex;   ///< "F", "M", or "all" (a synthesized population of both)
  std::string band;  ///< "18-30", or "all" (a synthesized population: its people have no age)
  std::int64_t people = 0;
  std::vector<double> values;  ///< per percentile, metres (NaN: nobody measured)
};

struct SizingTable {
  std::vector<double> percentiles;
  std::vector<std::string> measurements;  ///< in the set's order
  std::vector<std::string> groups;        ///< "F 18-30", ..., in order
  std::vector<SizingRow> rows;            ///< measurement-major, groups in order
};

/// \throw Error(usage) for an unknown measurement, bands not increasing, percentiles outside
/// 0..100, an unknown model; Error(database) as reading does.
SizingTable sizing_table(const store::Connection& db, const SizingOptions& options);

/// The p-th percentile (0..100) of `values`, linearly interpolated between ranks (sorts them).
double percentile_of(std::vector<double>& values, double p);

}  // namespace bodyspace::app
