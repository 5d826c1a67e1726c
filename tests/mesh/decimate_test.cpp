#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "common/errors.h"
#include "common/file_util.h"
#include "helpers.h"
#include "mesh/decimate.h"
#include "mesh/decimation_cache.h"
#include "mesh/geometry.h"
#include "mesh/topology.h"

using namespace bodyspace;

TEST_CASE("decimation reaches the target and maps every fine vertex onto the coarse surface", "[mesh][decimate]") {
  const mesh::Mesh fine = test::icosphere(4, 1.0);  // 2562 vertices
  const auto r = mesh::decimate(fine.positions, fine.triangles, 400);
  CHECK(r.positions.rows() <= 400);
  CHECK(r.positions.rows() >= 360);
  CHECK(mesh::boundary_edges(r.triangles).empty());  // still closed
  CHECK(mesh::enclosed_volume(r.positions, r.triangles) == Approx(4.0 / 3.0 * M_PI).epsilon(0.05));
  REQUIRE(r.coarse_to_fine.size() == static_cast<size_t>(r.positions.rows()));
  for (size_t c = 0; c < r.coarse_to_fine.size(); ++c)
    CHECK(r.positions.row(static_cast<Eigen::Index>(c)) == fine.positions.row(r.coarse_to_fine[c]));
  REQUIRE(r.fine_to_coarse.size() == static_cast<size_t>(fine.vertex_count()));
  const mesh::Points back = r.upsample(r.positions);
  double worst = 0;
  for (int i = 0; i < fine.vertex_count(); ++i) {
    const auto& sp = r.fine_to_coarse[static_cast<size_t>(i)];
    REQUIRE(sp.triangle >= 0);
    CHECK(sp.barycentric.minCoeff() >= -1e-12);
    CHECK(sp.barycentric.sum() == Approx(1.0));
    worst = std::max(worst, (back.row(i) - fine.positions.row(i)).norm());
  }
  // The coarse sphere's chords lie within a few percent of the radius of the fine one.
  CHECK(worst < 0.03);
}

TEST_CASE("the fine-to-coarse map carries a coarse deformation to the fine mesh", "[mesh][decimate]") {
  const mesh::Mesh fine = test::icosphere(3, 1.0);
  const auto r = mesh::decimate(fine.positions, fine.triangles, 100);
  // An affine motion of the coarse mesh must reappear exactly on the fine one.
  Eigen::Matrix3d A;
  A << 1.2, 0.1, 0, 0, 0.9, 0.2, 0.1, 0, 1.1;
  const Eigen::RowVector3d t(0.3, -0.2, 0.5);
  const mesh::Points moved = (r.positions * A.transpose()).rowwise() + t;
  const mesh::Points fine_moved = r.upsample(moved);
  const mesh::Points expected = (r.upsample(r.positions) * A.transpose()).rowwise() + t;
  CHECK((fine_moved - expected).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("decimation refuses nonsense targets", "[mesh][decimate][errors]") {
  const mesh::Mesh cube = test::unit_cube();
  CHECK_THROWS_AS(mesh::decimate(cube.positions, cube.triangles, 2), Error);
  CHECK_THROWS_AS(mesh::decimate(cube.positions, mesh::Triangles(0, 3), 10), Error);
}

namespace {
bool same_decimation(const mesh::DecimationResult& a, const mesh::DecimationResult& b) {
  if (a.positions != b.positions || a.triangles != b.triangles || a.coarse_to_fine != b.coarse_to_fine ||
      a.fine_to_coarse.size() != b.fine_to_coarse.size())
    return false;
  for (size_t i = 0; i < a.fine_to_coarse.size(); ++i)
    if (a.fine_to_coarse[i].triangle != b.fine_to_coarse[i].triangle || a.fine_to_coarse[i].barycentric != b.fine_to_coarse[i].barycentric)
      return false;
  return true;
}
}  // namespace

TEST_CASE("a decimation kept in the cache folder reads back exactly, and a damaged or foreign entry is made again", "[mesh][decimate]") {
  const mesh::Mesh fine = test::icosphere(3, 1.0);
  const test::TempDir dir;
  const std::filesystem::path folder = dir / "cache";
  const mesh::DecimationResult fresh = mesh::decimate(fine.positions, fine.triangles, 200);
  const std::filesystem::path entry = mesh::decimation_cache_entry(fine.positions, fine.triangles, 200, folder);
  CHECK(same_decimation(mesh::cached_decimate(fine.positions, fine.triangles, 200, folder), fresh));  // made, and kept
  REQUIRE(std::filesystem::exists(entry));
  CHECK(same_decimation(mesh::cached_decimate(fine.positions, fine.triangles, 200, folder), fresh));  // read back
  // Another target or another mesh is another entry.
  CHECK(mesh::decimation_cache_entry(fine.positions, fine.triangles, 201, folder) != entry);
  mesh::Points moved = fine.positions;
  moved(0, 0) += 1e-9;
  CHECK(mesh::decimation_cache_entry(moved, fine.triangles, 200, folder) != entry);
  // A damaged entry (cut short, or its indices out of range) is no result: made again and replaced.
  const std::string whole = read_file(entry);
  test::write_text(entry, whole.substr(0, whole.size() / 2));
  CHECK(same_decimation(mesh::cached_decimate(fine.positions, fine.triangles, 200, folder), fresh));
  CHECK(read_file(entry) == whole);
  std::string bad = whole;
  for (size_t i = 40; i < 60 && i < bad.size(); ++i) bad[i] = '\xff';
  test::write_text(entry, bad);
  CHECK(same_decimation(mesh::cached_decimate(fine.positions, fine.triangles, 200, folder), fresh));
  // One flipped bit in a weight passes every range check: the entry's hash catches it.
  bad = whole;
  bad[bad.size() - 100] = static_cast<char>(bad[bad.size() - 100] ^ 4);
  test::write_text(entry, bad);
  CHECK(same_decimation(mesh::cached_decimate(fine.positions, fine.triangles, 200, folder), fresh));
  CHECK(read_file(entry) == whole);
  // A file far bigger than any entry of this mesh is not read, and is replaced.
  test::write_text(entry, whole + std::string(20 * whole.size(), 'x'));
  CHECK(same_decimation(mesh::cached_decimate(fine.positions, fine.triangles, 200, folder), fresh));
  CHECK(read_file(entry) == whole);
  // A folder that cannot be made (a file stands there) is no error; nothing is kept.
  test::write_text(dir / "file", "x");
  CHECK(same_decimation(mesh::cached_decimate(fine.positions, fine.triangles, 200, dir / "file" / "cache"), fresh));
  // No folder: no caching.
  CHECK(same_decimation(mesh::cached_decimate(fine.positions, fine.triangles, 200, {}), fresh));
}
