// Bodies out of the database as files: one subject, or every subject a selection names.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include "app/conditions.h"
#include "mesh/mesh.h"
#include "store/catalogue.h"
#include "store/fit_screening.h"
#include "store/sqlite.h"

namespace bodyspace::app {

/// The subject's latest fit as a mesh in its template's topology (triangles, UVs).
/// \throw Error(database) naming the subject when it is unknown or has no fit.
mesh::Mesh subject_body(const store::Connection& db, store::CodecCache& codecs, const std::string& subject);

/// Writes the subject's latest fit; the format follows the extension (.ply, .obj, .drc).
void export_subject(const store::Connection& db, const std::string& subject, const std::filesystem::path& out);

struct ExportSummary {
  int written = 0;
  std::vector<store::DamagedFit> skipped;  ///< damaged fits left out (skip_damaged)
};

/// Writes `<dir>/<subject><extension>` for each body for which `where` holds (every body when
/// it is empty; `conditions` evaluates it). Damaged fits are found first (app/sound_fits.h): without
/// `skip_damaged` nothing is written when there is one.
/// \throw Error(usage) for another extension; Error(database) for ids that are not there, or
/// naming the damaged fits.
ExportSummary export_fits(const store::Connection& db, const Conditions& conditions, const std::string& where,
                          const std::filesystem::path& dir, const std::string& extension, bool skip_damaged = false);

}  // namespace bodyspace::app
