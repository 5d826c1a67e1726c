// Reading and writing PLY: ASCII and binary (little and big endian), with the vertex
// properties scanners write (positions, normals, confidence, colour, texture coordinates).
#pragma once
#include <filesystem>
#include <string>
#include <string_view>

#include "mesh/mesh.h"

namespace bodyspace::mesh {

enum class PlyFormat { ascii, binary_little_endian, binary_big_endian };

struct PlyWriteOptions {
  PlyFormat format = PlyFormat::binary_little_endian;  ///< binary LE: compact and fast
  bool double_precision = false;  ///< positions/normals/uvs as `double` instead of `float`
  std::string comment;            ///< an optional extra `comment` line in the header
};

/// Reads a PLY file. Vertex properties understood: x y z (required), nx ny nz, a
/// confidence named `quality` or `confidence`, red green blue (integer 0..255 or float
/// 0..1), and texture coordinates named s t, u v or texture_u texture_v. Faces come from
/// the `vertex_indices` (or `vertex_index`) list; polygons are triangulated as fans. Any
/// other element or property is read past and ignored.
/// \throw Error(input) naming the file and the header line (ASCII: the data line too)
///        or the element at fault: truncated data, counts larger than the file,
///        unknown property types, indices out of range, NaN or infinite values.
Mesh read_ply(const std::filesystem::path& path);

/// The same parser over bytes in memory; `source` names them in error messages.
Mesh parse_ply(std::string_view bytes, std::string_view source);

/// The PLY encoding of `mesh` with every property it has.
std::string serialize_ply(const Mesh& mesh, const PlyWriteOptions& options = {});

/// Writes `mesh` atomically (no half-written file is left on failure).
void write_ply(const Mesh& mesh, const std::filesystem::path& path,
               const PlyWriteOptions& options = {});

}  // namespace bodyspace::mesh
