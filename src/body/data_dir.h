// Where the MakeHuman assets are: --data, then $BODYSPACE_MAKEHUMAN_DATA, then the
// build's default (../shared/data/makehuman beside the source tree).
#pragma once
#include <filesystem>
#include <optional>
#include <string>

namespace bodyspace::body {

/// The environment variable that overrides the default data folder.
inline constexpr const char* kDataEnvVar = "BODYSPACE_MAKEHUMAN_DATA";

struct DataLocation {
  std::filesystem::path path;  ///< absolute path of the folder holding base.obj
  std::string found_by;        ///< "--data", "$BODYSPACE_MAKEHUMAN_DATA" or "default"
};

/// Resolves the MakeHuman data folder.
/// \throw Error(data) naming every place tried when none holds base.obj.
DataLocation find_makehuman_data(const std::optional<std::filesystem::path>& explicit_path = std::nullopt);

}  // namespace bodyspace::body
