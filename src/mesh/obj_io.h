// Reading and writing Wavefront OBJ: positions, texture coordinates, normals, polygon
// faces (triangulated) and groups, keeping enough to select one group as its own mesh.
#pragma once
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "mesh/mesh.h"

namespace bodyspace::mesh {

/// An OBJ file as read: the mesh over all `v` lines (in file order) and its triangles,
/// plus what OBJ keeps per face corner (texture coordinates) and per face (group).
struct ObjFile {
  Mesh mesh;                            ///< all vertices; triangles from every face
  Uvs texcoords;                        ///< the `vt` table
  Triangles corner_texcoords;           ///< per triangle corner: index into texcoords, or -1
  std::vector<int> triangle_group;      ///< per triangle: index into group_names
  std::vector<int> triangle_polygon;    ///< per triangle: index of the OBJ face it came from
  std::vector<std::string> group_names; ///< `g`/`o` names in order of first appearance ("" = none)

  /// Index of a group by name, or -1.
  int find_group(std::string_view name) const;
};

/// Reads an OBJ file. `v x y z [w]` (w ignored; `v x y z r g b` colours kept), `vt u v`,
/// `vn`, `f` with any of v, v/vt, v//vn, v/vt/vn and negative (relative) indices; quads
/// and n-gons are triangulated as fans. `g` and `o` start a group (the first name is used).
/// Per-vertex UVs are filled from the first texture coordinate each vertex is used with.
/// \throw Error(input) naming the file and line: malformed numbers, faces with fewer than
///        three corners, indices out of range, NaN or infinite values.
ObjFile read_obj(const std::filesystem::path& path);

/// The same parser over bytes in memory; `source` names them in error messages.
ObjFile parse_obj(std::string_view bytes, std::string_view source);

/// The triangles of one group as a mesh of their own: only the vertices they use, kept
/// in their original relative order; `vertex_map[new] = old` when given.
/// \throw Error(input) when the group does not exist.
Mesh select_group(const ObjFile& obj, std::string_view group, std::vector<int>* vertex_map = nullptr);

/// The OBJ encoding of `mesh`: v (and vn, vt when present, one per vertex) and f lines.
std::string serialize_obj(const Mesh& mesh);

/// The same with seam-exact texture coordinates: a `vt` table and, per triangle corner,
/// an index into it (as the template keeps them), instead of one UV per vertex.
std::string serialize_obj(const Mesh& mesh, const Uvs& texcoords, const Triangles& corner_texcoords);

/// Writes `mesh` as OBJ atomically.
void write_obj(const Mesh& mesh, const std::filesystem::path& path);

}  // namespace bodyspace::mesh
