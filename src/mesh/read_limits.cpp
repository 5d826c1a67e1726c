#include "mesh/read_limits.h"

#include <cstdlib>

#include "common/errors.h"

namespace bodyspace::mesh {
namespace {
std::uint64_t from_env(const char* name, std::uint64_t fallback) {
  const char* v = std::getenv(name);
  if (!v || !*v) return fallback;
  char* end = nullptr;
  const unsigned long long n = std::strtoull(v, &end, 10);
  if (*end != '\0' || n == 0 || v[0] == '-')
    throw Error(ErrorKind::usage, std::string(name) + "='" + v + "': give a positive whole number");
  return n;
}

void check(std::uint64_t count, std::uint64_t limit, const char* what, const char* variable, const std::string& src) {
  if (count <= limit) return;
  throw Error(ErrorKind::input, src + ": " + std::to_string(count) + " " + what + ", more than bodyspace reads (" +
                                    std::to_string(limit) + "; raise " + variable + " to read it)");
}
}  // namespace

ReadLimits read_limits() {
  ReadLimits l;
  l.vertices = from_env("BODYSPACE_MAX_VERTICES", l.vertices);
  l.triangles = from_env("BODYSPACE_MAX_TRIANGLES", l.triangles);
  return l;
}

void check_vertex_count(std::uint64_t count, const ReadLimits& limits, const std::string& src) {
  check(count, limits.vertices, "vertices", "BODYSPACE_MAX_VERTICES", src);
}
void check_triangle_count(std::uint64_t count, const ReadLimits& limits, const std::string& src) {
  check(count, limits.triangles, "triangles", "BODYSPACE_MAX_TRIANGLES", src);
}

}  // namespace bodyspace::mesh
