#include "common/cache_folder.h"

#include <cctype>
#include <cstdlib>
#include <string>

namespace bodyspace {

std::filesystem::path cache_folder() {
  auto set = [](const char* name) -> std::string {
    const char* v = std::getenv(name);
    return v ? std::string(v) : std::string();
  };
  const std::string own = set("BODYSPACE_CACHE_DIR");
  std::string lower = own;
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (lower == "off") return {};
  if (!own.empty()) return own;
  const std::string xdg = set("XDG_CACHE_HOME");
  if (!xdg.empty() && std::filesystem::path(xdg).is_absolute()) return std::filesystem::path(xdg) / "bodyspace";
  const std::string home = set("HOME");
  if (!home.empty()) return std::filesystem::path(home) / ".cache" / "bodyspace";
  return {};
}

}  // namespace bodyspace
