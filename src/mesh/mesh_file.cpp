#include "mesh/mesh_file.h"

#include <algorithm>
#include <cctype>

#include "common/errors.h"
#include "mesh/draco_io.h"
#include "mesh/obj_io.h"

namespace bodyspace::mesh {
namespace {
std::string lower_extension(const std::filesystem::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}
}  // namespace

Mesh read_mesh(const std::filesystem::path& path) {
  const std::string ext = lower_extension(path);
  if (ext == ".ply") return read_ply(path);
  if (ext == ".obj") return read_obj(path).mesh;
  if (ext == ".drc") return read_drc(path);
  throw_input(path.string() + ": unknown mesh format '" + ext + "' (expected .ply, .obj or .drc)");
}

void write_mesh(const Mesh& mesh, const std::filesystem::path& path, const PlyWriteOptions& ply) {
  const std::string ext = lower_extension(path);
  if (ext == ".ply") return write_ply(mesh, path, ply);
  if (ext == ".obj") return write_obj(mesh, path);
  if (ext == ".drc") return write_drc(mesh, path);
  throw_usage(path.string() + ": unknown mesh format '" + ext + "' (expected .ply, .obj or .drc)");
}

}  // namespace bodyspace::mesh
