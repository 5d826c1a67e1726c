// MakeHuman morph targets: sparse per-vertex offsets of the base mesh, parsed exactly and
// applied as v = base + sum_k w_k * offset_k.
#pragma once
#include <filesystem>
#include <string_view>
#include <vector>

#include "mesh/mesh.h"

namespace bodyspace::body {

/// MakeHuman's base-mesh unit is the decimetre; the project works in metres.
inline constexpr double kMakeHumanUnit = 0.1;

struct Target {
  std::vector<int> vertices;  ///< base.obj vertex ids (0-based), in file order
  mesh::Points offsets;       ///< one row per entry of `vertices`, metres
};

/// Parses a `.target` file: `#` comments, then `vertex_id dx dy dz` lines.
/// \throw Error(input) naming the file and line for malformed lines, non-finite numbers,
///        or a vertex id outside [0, vertex_count).
Target parse_target(std::string_view text, std::string_view source, int vertex_count);
Target read_target(const std::filesystem::path& path, int vertex_count);

/// positions += weight * target (rows of `positions` are base.obj vertices).
void apply_target(const Target& target, double weight, mesh::Points& positions);

}  // namespace bodyspace::body
