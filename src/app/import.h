// Importing a manifest into a database: each subject in its own transaction (subject, scan,
// fit together or not at all), so an import that is killed leaves a consistent database and
// a rerun skips what is already there. Bad rows are reported with their line and reason
// while the rest proceed. With several jobs, reading and fitting run in parallel and one
// writer commits in manifest order.
#pragma once
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "app/makehuman_space.h"
#include "fit/registration.h"
#include "store/catalogue.h"
#include "store/manifest.h"
#include "store/sqlite.h"

namespace bodyspace::app {

struct ImportOptions {
  int jobs = 1;         ///< rows read and fitted at once
  fit::FitOptions fit;  ///< for rows with a scan and markers, fitted from the template
  /// A model to fit every scan row with (rows may name their own in a `model` column): with
  /// markers, the model is the registration's prior; without, the markerless search. Empty:
  /// scans are fitted from the template, and need markers.
  std::string model;
  /// Where the models are read from: another database (a shard imported on a cluster node
  /// reads the survey's models, read-only); null: the database imported into.
  const store::Connection* models_from = nullptr;
  double marker_sigma_m = scan::kMarkerSigmaMetres;  ///< the markers' noise, for fits with a model
  /// Scan rows with markers and no model are fitted in MakeHuman's shape space of the row's sex
  /// first, then registered from that body (app/parametric_fit.h, `fit --prior makehuman`);
  /// `makehuman` is the model whose spaces they are fitted in. Otherwise from the template.
  bool makehuman_prior = false;
  body::MakeHuman* makehuman = nullptr;
  MakeHumanSpaceOptions makehuman_space;  ///< the spaces' size (smaller ones for tests)
  store::CodecOptions codec;
  bool progress = true;  ///< on a terminal
  /// Only this shard's rows (store::shard_rows); the others are not read, fitted or reported.
  std::optional<store::Shard> shard;
};

struct RowFailure {
  int line = 0;
  std::string subject;
  std::string reason;
};

struct ImportSummary {
  int imported = 0, skipped = 0, failed = 0;
  size_t first_row = 0, last_row = 0;  ///< the manifest rows [first, last) this import covered (0-based)
  double seconds = 0;
  std::vector<RowFailure> failures;
};

/// Imports every row of the manifest. `tmpl` is stored (once) and every body must be in its
/// topology. \throw Error(input) when the manifest as a whole is unreadable; Error(database)
/// when the database itself fails (rows already committed stay).
ImportSummary import_manifest(store::Connection& db, const std::filesystem::path& manifest, store::TemplateRecord tmpl,
                              const ImportOptions& options);

}  // namespace bodyspace::app
