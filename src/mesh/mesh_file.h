// Reading and writing a mesh by file extension (.ply, .obj or .drc).
#pragma once
#include <filesystem>

#include "mesh/mesh.h"
#include "mesh/ply_io.h"

namespace bodyspace::mesh {

/// Reads .ply, .obj or .drc (by extension, case-insensitive).
/// \throw Error(input) for another extension or a malformed file.
Mesh read_mesh(const std::filesystem::path& path);

/// Writes .ply (with `ply` options), .obj or .drc, atomically.
/// \throw Error(usage) for another extension.
void write_mesh(const Mesh& mesh, const std::filesystem::path& path, const PlyWriteOptions& ply = {});

}  // namespace bodyspace::mesh
