// Taking and storing fits' measurements (`bodyspace db measure`, and `db migrate` for the
// fits a database held before they were kept): the fits are decoded a block at a time and
// measured on every core, and each block is stored in one transaction, so memory stays flat
// and a run that is stopped keeps what it stored.
#pragma once
#include <cstdint>

#include <vector>

#include "store/fit_screening.h"
#include "store/sqlite.h"

namespace bodyspace::app {

struct MeasureOptions {
  bool all = false;  ///< take every fit's again (else only those with none stored)
  bool skip_damaged = false;  ///< leave damaged fits unmeasured, listing them (app/sound_fits.h)
  bool progress = false;
};

struct MeasureSummary {
  std::int64_t measured = 0;
  double seconds = 0;
  std::vector<store::DamagedFit> skipped;
};

/// Damaged fits are found first: without skip_damaged, one stops the command before it
/// measures anything. \throw Error(database) naming the fits (and subjects) that are
/// damaged, or whose body does not decode; what was stored before stays.
MeasureSummary measure_fits(store::Connection& db, const MeasureOptions& options);

}  // namespace bodyspace::app
