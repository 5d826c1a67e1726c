#include <catch2/catch.hpp>

#include "common/errors.h"
#include "helpers.h"
#include "mesh/decimate.h"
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
