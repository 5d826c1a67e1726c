// Coregistration rounds stored in a database (migration 0009, `bodyspace db register`): each
// round's models, options and report, and which fit each subject got in it (what a killed
// round resumes from, and what its report's movement is measured against).
#pragma once
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "store/sqlite.h"

namespace bodyspace::store {

struct RoundRecord {
  int round = 0;
  int components = 0;
  std::map<char, std::string> models;  ///< the model of each sex the round refits with
  std::string options = "{}";          ///< JSON: how the refits ran
  std::int64_t subjects = 0;           ///< those it refits
  std::optional<std::string> report;   ///< JSON; none while it is not finished
  std::string started_at, finished_at;
};

struct RoundFit {
  std::int64_t fit_id = 0, subject_id = 0;
  std::optional<std::int64_t> previous_fit_id;
  double movement_m = 0;
  /// mesh::area_distortion of the fit and of the previous one: the 99th-percentile triangle's, the worst's
  double area_distortion = 1, previous_area_distortion = 1;
  double worst_area_distortion = 1, previous_worst_area_distortion = 1;
};

/// Every round, oldest first.
std::vector<RoundRecord> load_rounds(const Connection& db);
/// Inserts the round (its report empty). \throw Error(database) when it exists.
void insert_round(Connection& db, const RoundRecord& round);
/// The round's report, and its end time now.
void finish_round(Connection& db, int round, const std::string& report_json);
/// Records the round's fit of a subject (in the caller's transaction, with the fit itself).
void insert_round_fit(Connection& db, int round, const RoundFit& fit);
/// The fits the round has made so far.
std::vector<RoundFit> round_fits(const Connection& db, int round);

}  // namespace bodyspace::store
