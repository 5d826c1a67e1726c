// The policy of the whole-database commands (export, db measure, model build) towards damaged
// fits: found before anything starts (store/fit_screening.h), then either the command stops,
// naming them, before it writes anything, or, on request (--skip-damaged), it goes on without
// them and lists them.
#pragma once
#include <cstdint>
#include <vector>

#include "store/fit_screening.h"
#include "store/sqlite.h"

namespace bodyspace::app {

/// The fits of `fit_ids` that are sound, in their order. The damaged ones go to `skipped`
/// when `skip_damaged`; otherwise any is an Error(database) naming each (fit and subject) and
/// saying how to skip them.
std::vector<std::int64_t> sound_fits(const store::Connection& db, const std::vector<std::int64_t>& fit_ids, bool skip_damaged,
                                     std::vector<store::DamagedFit>& skipped);

}  // namespace bodyspace::app
