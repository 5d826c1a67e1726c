#include "app/sound_fits.h"

#include <set>

#include "common/errors.h"

namespace bodyspace::app {

std::vector<std::int64_t> sound_fits(const store::Connection& db, const std::vector<std::int64_t>& fit_ids, bool skip_damaged,
                                     std::vector<store::DamagedFit>& skipped) {
  std::vector<store::DamagedFit> damaged = store::find_damaged_fits(db, fit_ids);
  if (damaged.empty()) return fit_ids;
  if (!skip_damaged)
    throw Error(ErrorKind::database, db.path().string() + ": " + std::to_string(damaged.size()) + " of the " +
                                         std::to_string(fit_ids.size()) + " fits are damaged, so nothing was done: " +
                                         store::describe_damaged_fits(damaged) +
                                         " (--skip-damaged goes on without them; db check lists every problem)");
  std::set<std::int64_t> bad;
  for (const auto& d : damaged) bad.insert(d.fit_id);
  std::vector<std::int64_t> sound;
  sound.reserve(fit_ids.size() - damaged.size());
  for (const std::int64_t id : fit_ids)
    if (!bad.count(id)) sound.push_back(id);
  skipped.insert(skipped.end(), std::make_move_iterator(damaged.begin()), std::make_move_iterator(damaged.end()));
  return sound;
}

}  // namespace bodyspace::app
