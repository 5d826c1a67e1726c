// `bodyspace db landmarks add`: a lab's own marker names, read from a name,vertex[,description]
// CSV against the database's one template and stored as a named set (store/landmark_sets.h).
#pragma once
#include <cstddef>
#include <filesystem>
#include <string>

#include "store/sqlite.h"

namespace bodyspace::app {

struct AddedLandmarkSet {
  std::size_t landmarks = 0;
  std::string template_name;
};

/// Stores the file's landmarks as set `name` (replacing a set of that name).
/// \throw Error(usage) for a database without exactly one template; Error(input) naming the
/// file and line of a malformed landmark or a vertex the template does not have.
AddedLandmarkSet add_landmark_set(store::Connection& db, const std::string& name, const std::filesystem::path& file);

}  // namespace bodyspace::app
