#include "mesh/read_limits.h"

#include <atomic>

#include "common/errors.h"

namespace bodyspace::mesh {
namespace {
void check(std::uint64_t count, std::uint64_t limit, const char* what, const char* variable, const std::string& src) {
  if (count <= limit) return;
  throw Error(ErrorKind::input, src + ": " + std::to_string(count) + " " + what + ", more than bodyspace reads (" +
                                    std::to_string(limit) + "; raise " + variable + " to read it)");
}
// Set once at start-up by the program, read by every reader on any thread.
std::atomic<std::uint64_t> max_vertices{ReadLimits{}.vertices}, max_triangles{ReadLimits{}.triangles};
}  // namespace

ReadLimits read_limits() { return {max_vertices.load(), max_triangles.load()}; }

void set_read_limits(const ReadLimits& limits) {
  if (limits.vertices == 0 || limits.triangles == 0) throw_usage("read limits must be positive");
  max_vertices = limits.vertices;
  max_triangles = limits.triangles;
}

void check_vertex_count(std::uint64_t count, const ReadLimits& limits, const std::string& src) {
  check(count, limits.vertices, "vertices", "BODYSPACE_MAX_VERTICES", src);
}
void check_triangle_count(std::uint64_t count, const ReadLimits& limits, const std::string& src) {
  check(count, limits.triangles, "triangles", "BODYSPACE_MAX_TRIANGLES", src);
}

}  // namespace bodyspace::mesh
