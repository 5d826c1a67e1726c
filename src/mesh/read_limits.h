// The largest mesh bodyspace reads. Readers check a file's declared counts against these
// (and against the bytes the file actually holds) before allocating anything for them, so
// a hostile header cannot make bodyspace reserve gigabytes. A whole-body scan is 0.1-1
// million triangles; the registration needs about 0.4 KB a scan triangle (a 4.5 million
// triangle scan: 1.8 GB at its peak), so the default 10 million keeps a fit under ~4 GB.
#pragma once
#include <cstdint>
#include <string>

namespace bodyspace::mesh {

struct ReadLimits {
  std::uint64_t vertices = 6'000'000;    ///< the CLI's BODYSPACE_MAX_VERTICES
  std::uint64_t triangles = 10'000'000;  ///< the CLI's BODYSPACE_MAX_TRIANGLES (after splitting polygons)
};

/// The limits every reader applies: the defaults, or what set_read_limits gave.
ReadLimits read_limits();
/// Sets the process's limits (the CLI does, from its environment). \throw Error(usage) for a
/// zero limit.
void set_read_limits(const ReadLimits& limits);

/// \throw Error(input) "SRC: N vertices, more than bodyspace reads (LIMIT; raise
/// BODYSPACE_MAX_VERTICES)" when `count` exceeds the limit. `what` is "vertices" or "triangles".
void check_vertex_count(std::uint64_t count, const ReadLimits& limits, const std::string& src);
void check_triangle_count(std::uint64_t count, const ReadLimits& limits, const std::string& src);

}  // namespace bodyspace::mesh
