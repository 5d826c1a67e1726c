// What is in a database (`db info`) and whether it is sound (`db check`).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "store/sqlite.h"

namespace bodyspace::store {

struct DatabaseInfo {
  std::string path;
  std::int64_t file_bytes = 0;
  int schema_version = 0;
  std::int64_t templates = 0, subjects = 0, scans = 0, fits = 0, models = 0;
  std::int64_t female = 0, male = 0;      ///< subjects by sex
  double fit_bytes_mean = 0;              ///< stored bytes per fit
  double fit_max_error_m = 0;             ///< the largest recorded codec error
  std::vector<std::string> template_names;
};
DatabaseInfo database_info(const Connection& db);

struct CheckReport {
  std::vector<std::string> problems;  ///< empty: the database is sound
  std::int64_t fits_decoded = 0;
  std::int64_t models_loaded = 0;
  std::int64_t fits_unmeasured = 0;   ///< fits with no stored measurements (not a problem: db measure takes them)
};
/// SQLite's integrity and foreign-key checks, then every fit decoded (finite positions, the
/// template's vertex count) and every model loaded (whole, finite, of its template's size).
/// `progress`: the decoding, on a terminal.
CheckReport check_database(const Connection& db, bool progress = false);

}  // namespace bodyspace::store
