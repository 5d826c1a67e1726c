// Reading and writing a mesh by file extension (.ply or .obj).
#pragma once
#include <filesystem>

#include "mesh/mesh.h"
#include "mesh/ply_io.h"

namespace bodyspace::mesh {

/// Reads .ply or .obj (by extension, case-insensitive).
/// \throw Error(input) for another extension or a malformed file.
Mesh read_mesh(const std::filesystem::path& path);

/// Writes .ply (with `ply` options) or .obj, atomically.
/// \throw Error(usage) for another extension.
void write_mesh(const Mesh& mesh, const std::filesystem::path& path, const PlyWriteOptions& ply = {});

}  // namespace bodyspace::mesh
