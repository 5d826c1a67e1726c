// Draco files (.drc) for whole meshes: positions (and UVs when present) with their
// triangles. Written with Draco's sequential mesh encoding, which keeps the vertex order, so
// a body in template topology stays in template topology; positions are quantised to 14 bits
// over the bounding box (about 0.1 mm on a body), UVs to 12.
#pragma once
#include <filesystem>
#include <string>
#include <string_view>

#include "mesh/mesh.h"

namespace bodyspace::mesh {

std::string serialize_drc(const Mesh& mesh);
void write_drc(const Mesh& mesh, const std::filesystem::path& path);

/// \throw Error(input) naming `source` when the bytes are not a Draco triangle mesh.
Mesh parse_drc(std::string_view bytes, std::string_view source);
Mesh read_drc(const std::filesystem::path& path);

}  // namespace bodyspace::mesh
