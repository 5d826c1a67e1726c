// Named landmark sets stored in a database (migration 0003): a lab's marker names mapped to
// template vertices.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "body/landmarks.h"
#include "store/sqlite.h"

namespace bodyspace::store {

/// Stores (replaces) the set. \throw Error(usage) for a vertex outside the template or an empty set.
void save_landmark_set(Connection& db, const std::string& name, std::int64_t template_id, const std::vector<body::Landmark>& set);
/// The set of that name, or nothing. \throw Error(database) naming it when it is malformed.
std::optional<std::vector<body::Landmark>> load_landmark_set(const Connection& db, const std::string& name);
/// Names and sizes, by name.
std::vector<std::pair<std::string, int>> list_landmark_sets(const Connection& db);

}  // namespace bodyspace::store
