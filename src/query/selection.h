// Choosing bodies by a condition the user writes (`bodyspace model build --where`): the
// condition is compiled by SQLite in a query session, read-only and one statement, like any
// query, so no user text reaches a connection that can write.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace bodyspace::query {

/// The fit ids of the bodies (the `bodies` view: each subject's latest fit) for which
/// `condition` holds, in subject order; every body when it is empty.
/// \throw Error(query) naming "--where" with a caret, for a condition SQLite refuses or one
///        that tries to write.
std::vector<std::int64_t> select_fit_ids(const std::filesystem::path& database, const std::string& condition);

}  // namespace bodyspace::query
