#include "body/data_dir.h"

#include <vector>

#include "common/errors.h"

namespace bodyspace::body {

DataLocation find_makehuman_data(const std::optional<std::filesystem::path>& explicit_path,
                                 const std::string& found_by) {
  std::vector<std::pair<std::filesystem::path, std::string>> candidates;
  if (explicit_path) {
    candidates.emplace_back(*explicit_path, found_by);
  } else {
    candidates.emplace_back(BODYSPACE_DEFAULT_MAKEHUMAN_DATA, "default");
    candidates.emplace_back(BODYSPACE_FETCHED_MAKEHUMAN_DATA, "./run's fetch");
    candidates.emplace_back("../shared/data/makehuman", "default");
  }
  std::string tried;
  for (const auto& [path, how] : candidates) {
    std::error_code ec;
    if (std::filesystem::is_regular_file(path / "base.obj", ec)) {
      return {std::filesystem::weakly_canonical(path, ec), how};
    }
    tried += "\n  " + path.string() + " (" + how + ")";
  }
  throw_data(
      "MakeHuman data folder not found (no base.obj in any of:" + tried +
      ")\n  scripts/fetch-makehuman DIR installs it (./run does, into .data/makehuman, when it finds none), or use a clone "
      "of makehumancommunity/makehuman, folder makehuman/data (bodyspace: --data DIR or $BODYSPACE_MAKEHUMAN_DATA)");
}

}  // namespace bodyspace::body
