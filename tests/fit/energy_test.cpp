#include <catch2/catch.hpp>

#include "common/random.h"
#include "fit/energy.h"
#include "helpers.h"
#include "mesh/topology.h"

using namespace bodyspace;

TEST_CASE("energy gradients match finite differences", "[fit][energy]") {
  const mesh::Mesh s = test::icosphere(1);
  const auto edges = mesh::unique_edges(s.triangles);
  const int n = s.vertex_count();
  Random rng(3);
  fit::Transforms X = fit::identity_transforms(n);
  for (Eigen::Index i = 0; i < X.size(); ++i) X.data()[i] += rng.normal(0, 0.05);
  std::vector<fit::PointTerm> cs;
  for (int i = 0; i < n; i += 3) {
    fit::PointTerm c;
    c.vertex[0] = i;
    c.target = s.positions.row(i) * 1.1;
    c.weight = 0.5 + 0.1 * i;
    cs.push_back(c);
  }
  fit::PointTerm tri;  // a barycentric constraint over a triangle
  tri.count = 3;
  for (int k = 0; k < 3; ++k) tri.vertex[k] = s.triangles(4, k);
  tri.coeff[0] = 0.2;
  tri.coeff[1] = 0.5;
  tri.coeff[2] = 0.3;
  tri.target << 0.3, -0.2, 0.9;
  cs.push_back(tri);
  const double beta = 0.7;
  auto energy = [&](const fit::Transforms& T) {
    return fit::constraint_energy(cs, s.positions, T, nullptr) + beta * fit::smoothness_energy(edges, T, nullptr);
  };
  fit::Transforms G = fit::Transforms::Zero(X.rows(), 3);
  fit::constraint_energy(cs, s.positions, X, &G);
  fit::smoothness_energy(edges, X, &G, beta);
  const double h = 1e-6;
  double worst = 0;
  for (Eigen::Index i = 0; i < X.size(); i += 7) {
    fit::Transforms Xp = X, Xm = X;
    Xp.data()[i] += h;
    Xm.data()[i] -= h;
    const double fd = (energy(Xp) - energy(Xm)) / (2 * h);
    worst = std::max(worst, std::abs(fd - G.data()[i]) / std::max(1.0, std::abs(fd)));
  }
  CHECK(worst < 1e-6);
}

TEST_CASE("identity transforms leave the source in place", "[fit][energy]") {
  const mesh::Mesh s = test::icosphere(1);
  const auto X = fit::identity_transforms(s.vertex_count());
  CHECK((fit::apply_transforms(s.positions, X) - s.positions).cwiseAbs().maxCoeff() == 0.0);
  CHECK(fit::smoothness_energy(mesh::unique_edges(s.triangles), X, nullptr) == 0.0);
}
