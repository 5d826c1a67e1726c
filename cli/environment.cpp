#include "environment.h"

#include <cstdlib>
#include <string>

#include "common/errors.h"
#include "mesh/read_limits.h"
#include "store/sqlite.h"

namespace bodyspace::cli {
namespace {
// A whole number in [low, high] from the variable, or `fallback` when it is unset or empty.
std::uint64_t number(const char* name, std::uint64_t fallback, std::uint64_t low, std::uint64_t high,
                     const char* expected) {
  const char* v = std::getenv(name);
  if (!v || !*v) return fallback;
  char* end = nullptr;
  const unsigned long long n = std::strtoull(v, &end, 10);
  if (*end != '\0' || v[0] == '-' || n < low || n > high) throw_usage(std::string(name) + "='" + v + "': " + expected);
  return n;
}
}  // namespace

void apply_environment() {
  mesh::ReadLimits limits;
  limits.vertices = number("BODYSPACE_MAX_VERTICES", limits.vertices, 1, UINT64_MAX, "give a positive whole number");
  limits.triangles = number("BODYSPACE_MAX_TRIANGLES", limits.triangles, 1, UINT64_MAX, "give a positive whole number");
  mesh::set_read_limits(limits);
  store::set_busy_timeout_ms(
      static_cast<int>(number("BODYSPACE_BUSY_TIMEOUT_MS", static_cast<std::uint64_t>(store::busy_timeout_ms()), 0,
                              86'400'000, "give milliseconds, 0 to 86400000")));
}

std::optional<std::filesystem::path> data_folder_from_environment() {
  const char* v = std::getenv("BODYSPACE_MAKEHUMAN_DATA");
  if (!v || !*v) return std::nullopt;
  return std::filesystem::path(v);
}

}  // namespace bodyspace::cli
