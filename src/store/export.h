// Bodies out of the database as files: one subject, or every subject a selection names.
#pragma once
#include <filesystem>
#include <string>

#include "mesh/mesh.h"
#include "store/catalogue.h"
#include "store/sqlite.h"

namespace bodyspace::store {

/// The subject's latest fit as a mesh in its template's topology (triangles, UVs).
/// \throw Error(database) naming the subject when it is unknown or has no fit.
mesh::Mesh subject_body(const Connection& db, CodecCache& codecs, const std::string& subject);

/// Writes the subject's latest fit; the format follows the extension (.ply, .obj, .drc).
void export_subject(const Connection& db, const std::string& subject, const std::filesystem::path& out);

/// Writes `<dir>/<subject><extension>` for every row of the `bodies` view that `where` (an
/// SQL expression over its columns; empty: all) selects. Returns how many were written.
/// \throw Error(database) when the expression does not compile.
int export_selection(const Connection& db, const std::string& where, const std::filesystem::path& dir,
                     const std::string& extension);

}  // namespace bodyspace::store
