// Test helpers: small meshes built in code, temporary folders, the MakeHuman data and the CLI.
#pragma once
#include <filesystem>
#include <string>

#include "body/makehuman.h"
#include "mesh/mesh.h"

namespace bodyspace::test {

/// Unit cube [0,1]^3, 8 vertices, 12 outward triangles.
mesh::Mesh unit_cube();

/// Icosphere of radius r: 12 vertices subdivided `levels` times (level 3: 642 vertices).
mesh::Mesh icosphere(int levels, double radius = 1.0);

/// A fresh empty folder under the system temp dir, removed when the object dies.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

/// Writes `text` to `path` (creating folders).
void write_text(const std::filesystem::path& path, const std::string& text);

/// The MakeHuman model, loaded once for the whole test run.
body::MakeHuman& makehuman();

/// A person drawn from the default population with `seed`, written to DIR/bodies/NAME.ply
/// in template topology; returns its positions.
mesh::Points write_drawn_body(const std::filesystem::path& dir, const std::string& name, std::uint64_t seed);

/// Runs the bodyspace CLI with `args` (shell words); returns exit code and stdout+stderr.
struct CliResult {
  int code = -1;
  std::string output;
};
CliResult run_cli(const std::string& args);

/// The first column of the first row of `sql` on the database at `db` (read-only), as text;
/// "NULL" for NULL. \throw Error when the query gives no row.
std::string scalar_text(const std::string& db, const std::string& sql);

}  // namespace bodyspace::test
