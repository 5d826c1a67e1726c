#include <catch2/catch.hpp>

#include "common/errors.h"
#include "common/random.h"
#include "fit/marker_warp.h"

using namespace bodyspace;

namespace {
mesh::Points random_points(int n, std::uint64_t seed) {
  Random rng(seed);
  mesh::Points p(n, 3);
  for (Eigen::Index i = 0; i < p.size(); ++i) p.data()[i] = rng.uniform(-1, 1);
  return p;
}
}  // namespace

TEST_CASE("the marker warp takes every marker onto its target and is smooth between", "[fit][warp]") {
  const mesh::Points from = random_points(30, 1);
  mesh::Points to = from;
  Random rng(2);
  for (Eigen::Index i = 0; i < to.size(); ++i) to.data()[i] += rng.normal(0, 0.05);
  const fit::ThinPlateWarp warp(from, to, 0);
  CHECK((warp.apply(from) - to).cwiseAbs().maxCoeff() < 1e-9);
  // Between the markers the displacement stays of the markers' size (no overshoot spikes).
  const mesh::Points probe = random_points(200, 3) * 0.8;
  const double moved = (warp.apply(probe) - probe).rowwise().norm().maxCoeff();
  CHECK(moved < 0.25);
  // Smoothing trades exactness for smoothness: it no longer passes through the noisy targets.
  const fit::ThinPlateWarp smooth(from, to, 1.0);
  CHECK((smooth.apply(from) - to).rowwise().norm().maxCoeff() > 1e-3);
}

TEST_CASE("the marker warp reproduces an affine map exactly", "[fit][warp]") {
  const mesh::Points from = random_points(12, 4);
  Eigen::Matrix3d A;
  A << 1.1, 0.2, 0, -0.1, 0.9, 0.05, 0.03, 0, 1.2;
  const Eigen::RowVector3d t(0.3, -0.2, 1.5);
  const mesh::Points to = (from * A.transpose()).rowwise() + t;
  const fit::ThinPlateWarp warp(from, to, 0);
  const mesh::Points probe = random_points(50, 5) * 3;  // far outside the markers, too
  const mesh::Points expected = (probe * A.transpose()).rowwise() + t;
  CHECK((warp.apply(probe) - expected).cwiseAbs().maxCoeff() < 1e-8);
}

TEST_CASE("the marker warp refuses too few or coplanar markers", "[fit][warp]") {
  mesh::Points three = random_points(3, 6);
  CHECK_THROWS_AS(fit::ThinPlateWarp(three, three, 0), Error);
  mesh::Points flat = random_points(10, 7);
  flat.col(2).setZero();
  CHECK_THROWS_AS(fit::ThinPlateWarp(flat, flat, 0), Error);
}
