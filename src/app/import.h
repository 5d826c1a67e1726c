// Importing a manifest into a database: each subject in its own transaction (subject, scan,
// fit together or not at all), so an import that is killed leaves a consistent database and
// a rerun skips what is already there. Bad rows are reported with their line and reason
// while the rest proceed. With several jobs, reading and fitting run in parallel and one
// writer commits in manifest order.
#pragma once
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "fit/registration.h"
#include "store/catalogue.h"
#include "store/sqlite.h"

namespace bodyspace::app {

struct ImportOptions {
  int jobs = 1;         ///< rows read and fitted at once
  fit::FitOptions fit;  ///< for rows with a scan and markers, fitted from the template
  /// A model to fit every scan row with (rows may name their own in a `model` column): with
  /// markers, the model is the registration's prior; without, the markerless search. Empty:
  /// scans are fitted from the template, and need markers.
  std::string model;
  double marker_sigma_m = 0.005;  ///< the markers' noise, for fits with a model
  store::CodecOptions codec;
  bool progress = true;  ///< on a terminal
};

struct RowFailure {
  int line = 0;
  std::string subject;
  std::string reason;
};

struct ImportSummary {
  int imported = 0, skipped = 0, failed = 0;
  double seconds = 0;
  std::vector<RowFailure> failures;
};

/// Imports every row of the manifest. `tmpl` is stored (once) and every body must be in its
/// topology. \throw Error(input) when the manifest as a whole is unreadable; Error(database)
/// when the database itself fails (rows already committed stay).
ImportSummary import_manifest(store::Connection& db, const std::filesystem::path& manifest, store::TemplateRecord tmpl,
                              const ImportOptions& options);

}  // namespace bodyspace::app
