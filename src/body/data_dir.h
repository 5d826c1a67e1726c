// Where the MakeHuman assets are: a folder the caller names (the CLI's --data or
// $BODYSPACE_MAKEHUMAN_DATA), else the build's default (../shared/data/makehuman beside the
// source tree), else where ./run fetches it (.data/makehuman in the source tree), else
// ../shared/data/makehuman from the working folder.
#pragma once
#include <filesystem>
#include <optional>
#include <string>

namespace bodyspace::body {

struct DataLocation {
  std::filesystem::path path;  ///< absolute path of the folder holding base.obj
  std::string found_by;        ///< "--data", "$BODYSPACE_MAKEHUMAN_DATA", "default" or "./run's fetch"
};

/// Resolves the MakeHuman data folder: `explicit_path` alone when given (`found_by` says how it
/// was given, for messages), else the defaults in turn.
/// \throw Error(data) naming every place tried when none holds base.obj.
DataLocation find_makehuman_data(const std::optional<std::filesystem::path>& explicit_path = std::nullopt,
                                 const std::string& found_by = "--data");

}  // namespace bodyspace::body
