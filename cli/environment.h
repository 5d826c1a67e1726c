// The environment variables bodyspace reads, all in one place: the program reads them at
// start-up and hands their values to the library as settings (the library reads none).
//   BODYSPACE_MAKEHUMAN_DATA   the MakeHuman data folder, when --data is not given
//   BODYSPACE_MAX_VERTICES     the largest mesh the readers accept (default 6000000)
//   BODYSPACE_MAX_TRIANGLES    ... in triangles (default 10000000)
//   BODYSPACE_BUSY_TIMEOUT_MS  how long a writer waits for another's lock (default 10000)
#pragma once
#include <filesystem>
#include <optional>

namespace bodyspace::cli {

/// Applies the limits and the busy timeout. \throw Error(usage) naming the variable and its
/// value when one is set to something that is not a number in range.
void apply_environment();

/// $BODYSPACE_MAKEHUMAN_DATA, when set and not empty.
std::optional<std::filesystem::path> data_folder_from_environment();

}  // namespace bodyspace::cli
