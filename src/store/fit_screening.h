// Finding the damaged fits of a selection before a whole-database command starts (export,
// db measure, model build): each blob's header and checksum are checked without decoding it,
// so a damaged fit is met before any file is written or any pass begins, not part-way.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "store/sqlite.h"

namespace bodyspace::store {

struct DamagedFit {
  std::int64_t fit_id = 0;
  std::string subject;  ///< the subject's external id
  std::string reason;   ///< what is wrong with its bytes
  /// "fit 12 of subject 'S0003': checksum mismatch (truncated or damaged)"
  std::string description() const;
};

/// The fits of `fit_ids` whose stored bytes BodyCodec::damage finds wrong (or that name an unknown codec),
/// in the order given. \throw Error(database) for ids that are not fits.
std::vector<DamagedFit> find_damaged_fits(const Connection& db, const std::vector<std::int64_t>& fit_ids);

/// "fit 12 of subject 'S0003': ...; fit 40 of subject 'S0011': ..." (at most `limit`, then
/// "and N more").
std::string describe_damaged_fits(const std::vector<DamagedFit>& damaged, size_t limit = 5);

}  // namespace bodyspace::store
