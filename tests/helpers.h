// Test helpers: small meshes built in code, temporary folders, the MakeHuman data and the CLI.
#pragma once
#include <filesystem>
#include <functional>
#include <string>

#include "body/makehuman.h"
#include "common/image.h"
#include "mesh/mesh.h"
#include "scan/markers.h"
#include "scan/virtual_scanner.h"

namespace bodyspace::test {

/// Unit cube [0,1]^3, 8 vertices, 12 outward triangles.
mesh::Mesh unit_cube();

/// Icosphere of radius r: 12 vertices subdivided `levels` times (level 3: 642 vertices).
mesh::Mesh icosphere(int levels, double radius = 1.0);

/// A small, body-sized template for the registration's tests: a sphere of 0.3 m radius (642
/// vertices) whose icosahedron corners are 12 landmarks "l0".."l11".
struct SphereTemplate {
  mesh::Mesh tmpl = icosphere(3, 0.3);
  std::vector<body::Landmark> landmarks;
  SphereTemplate();
  /// A marker on each landmark vertex of `body`.
  std::vector<scan::Marker> markers_on(const mesh::Points& body) const;
};

/// The pixels of a picture within `tolerance` (per channel) of a colour: how many, and the box
/// they fill (x0 > x1 when none). What a test of a picture checks: a plot's curve colours, a
/// path drawn on a body, a body's outline against the background.
struct PixelBox {
  int count = 0, x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
  int width() const { return x1 - x0 + 1; }
  int height() const { return y1 - y0 + 1; }
};
PixelBox pixels_near(const Image& image, Rgb colour, int tolerance = 0);
/// The same for every pixel that is not the background colour (the outline of what is drawn).
PixelBox pixels_not(const Image& image, Rgb background, int tolerance = 0);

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

/// A folder that `make` fills once for a build of the CLI, shared by every test that asks for
/// `name` (copy what you change: other tests read it). Making a fixture (bodies generated and
/// imported, models built) is most of a CLI test's time, and more so under the sanitizers; a
/// lock orders the tests that ask at once, and one left half-made by a killed test is made again.
std::filesystem::path cached_fixture(const std::string& name, const std::function<void(const std::filesystem::path&)>& make);

/// Writes `text` to `path` (creating folders).
void write_text(const std::filesystem::path& path, const std::string& text);

/// The MakeHuman model, loaded once for the whole test run.
body::MakeHuman& makehuman();

/// A person drawn from the default population with `seed`, written to DIR/bodies/NAME.ply
/// in template topology; returns its positions.
mesh::Points write_drawn_body(const std::filesystem::path& dir, const std::string& name, std::uint64_t seed);

/// A person as the benchmarks draw and scan one (bench_fit, bench_measure): the population's
/// default person of `person_seed`, female or male, posed within 5 degrees, scanned by the
/// virtual scanner with `scan_seed`, 1 mm range noise and 5 mm marker noise.
struct ScannedPerson {
  mesh::Points truth;
  scan::Scan scan;
};
ScannedPerson bench_scanned_person(std::uint64_t person_seed, bool male, std::uint64_t scan_seed);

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
