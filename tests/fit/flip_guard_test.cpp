#include <catch2/catch.hpp>

#include "common/random.h"
#include "fit/fast_solver.h"
#include "fit/flip_guard.h"
#include "fit/fold_edges.h"
#include "helpers.h"
#include "mesh/geometry.h"
#include "mesh/topology.h"

using namespace bodyspace;

TEST_CASE("a vertex pushed through the surface flips its triangles and is masked with its rings", "[fit][flip]") {
  const mesh::Mesh s = test::icosphere(3);
  const mesh::Points normals = mesh::face_normals(s.positions, s.triangles);
  CHECK(fit::flipped_triangles(s.positions, s.triangles, normals).empty());
  // Vertex 0 slid along the surface past a neighbour: some of its triangles turn over.
  mesh::Points slid = s.positions;
  const mesh::Adjacency adj = mesh::vertex_adjacency(s.triangles, s.vertex_count());
  const int a = adj.neighbors[static_cast<size_t>(adj.offsets[0])];
  slid.row(0) = s.positions.row(0) + 2.5 * (s.positions.row(a) - s.positions.row(0));
  const std::vector<int> flipped = fit::flipped_triangles(slid, s.triangles, normals);
  REQUIRE(!flipped.empty());
  std::vector<char> corners(static_cast<size_t>(s.vertex_count()), 0);
  for (int f : flipped) {
    CHECK((s.triangles(f, 0) == 0 || s.triangles(f, 1) == 0 || s.triangles(f, 2) == 0));
    for (int k = 0; k < 3; ++k) corners[static_cast<size_t>(s.triangles(f, k))] = 1;
  }
  int n_corners = 0;
  for (char c : corners) n_corners += c;

  std::vector<char> masked(static_cast<size_t>(s.vertex_count()), 0);
  CHECK(fit::mask_around(s.triangles, adj, flipped, 0, masked) == n_corners);
  CHECK(masked == corners);
  // A second call over the same flips grows the mask by one ring more each time.
  const int more = fit::mask_around(s.triangles, adj, flipped, 1, masked);
  CHECK(more > n_corners);
  int count = 0;
  for (char m : masked) count += m;
  CHECK(count == n_corners + more);
}

TEST_CASE("solving a subset of the transforms is the exact minimiser over them", "[fit][flip]") {
  const mesh::Mesh s = test::icosphere(2, 0.3);
  const int n = s.vertex_count();
  const auto edges = mesh::unique_edges(s.triangles);
  Random rng(5);
  std::vector<fit::PointTerm> data, markers;
  for (int i = 0; i < n; ++i) {
    fit::PointTerm c;
    c.vertex[0] = i;
    c.target = s.positions.row(i) * 1.05 + Eigen::RowVector3d(rng.normal(0, 0.003), rng.normal(0, 0.003), rng.normal(0, 0.003));
    c.weight = i % 7 == 0 ? 0.0 : 1.0;
    data.push_back(c);
  }
  for (int i = 0; i < n; i += 11) {
    fit::PointTerm c;
    c.vertex[0] = i;
    c.target = s.positions.row(i) * 1.1;
    markers.push_back(c);
  }
  const double alpha = 1, beta = 0.5, gamma = 10;
  auto energy = [&](const fit::Transforms& T) {
    return alpha * fit::constraint_energy(data, s.positions, T, nullptr) + beta * fit::smoothness_energy(edges, T, nullptr) +
           gamma * fit::constraint_energy(markers, s.positions, T, nullptr);
  };
  // With every vertex free it is the fast solver's global minimum.
  fit::QuadraticSolver global(n, edges);
  global.reset(s.positions);
  const fit::Transforms best = global.solve(data, markers, alpha, beta, gamma, nullptr, false);
  fit::Transforms X = fit::identity_transforms(n);
  fit::solve_subset(s.positions, edges, data, alpha, markers, beta, gamma, std::vector<char>(static_cast<size_t>(n), 1), X);
  CHECK(energy(X) == Approx(energy(best)).epsilon(1e-6));
  // With half free, from the identity: lower than where it started, the rest untouched, and
  // no direction of the free transforms lowers it further (the gradient vanishes there).
  std::vector<char> half(static_cast<size_t>(n), 0);
  for (int i = 0; i < n / 2; ++i) half[static_cast<size_t>(i)] = 1;
  fit::Transforms Y = fit::identity_transforms(n);
  const double before = energy(Y);
  fit::solve_subset(s.positions, edges, data, alpha, markers, beta, gamma, half, Y);
  CHECK(energy(Y) < before);
  CHECK(Y.bottomRows(4 * (n - n / 2)) == fit::identity_transforms(n).bottomRows(4 * (n - n / 2)));
  fit::Transforms G = fit::Transforms::Zero(4 * n, 3);
  fit::constraint_energy(data, s.positions, Y, &G, alpha);
  fit::smoothness_energy(edges, Y, &G, beta);
  fit::constraint_energy(markers, s.positions, Y, &G, gamma);
  CHECK(G.topRows(4 * (n / 2)).cwiseAbs().maxCoeff() < 1e-6 * (1 + G.bottomRows(4 * (n - n / 2)).cwiseAbs().maxCoeff()));
}

TEST_CASE("fold edges tie the layers of a fold inside poor regions", "[fit][flip]") {
  // Two parallel sheets 3 mm apart (a fold's layers): far apart along any mesh path.
  mesh::Points p(8, 3);
  p << 0, 0, 0, 0.01, 0, 0, 0, 0.01, 0, 0.01, 0.01, 0,  //
      0, 0, 0.003, 0.01, 0, 0.003, 0, 0.01, 0.003, 0.01, 0.01, 0.003;
  const std::vector<std::pair<int, int>> mesh_edges = {{0, 1}, {0, 2}, {1, 3}, {2, 3}, {4, 5}, {4, 6}, {5, 7}, {6, 7}};
  Eigen::VectorXd region = Eigen::VectorXd::Zero(8);
  auto folds = fit::fold_edges(p, region, 0.005, mesh_edges);
  // Each vertex meets the one across the fold; no mesh edge repeats.
  for (int v = 0; v < 4; ++v) CHECK(std::find(folds.begin(), folds.end(), std::make_pair(v, v + 4)) != folds.end());
  for (const auto& e : folds) {
    CHECK(e.first < e.second);
    CHECK(std::find(mesh_edges.begin(), mesh_edges.end(), e) == mesh_edges.end());
    CHECK((p.row(e.first) - p.row(e.second)).norm() <= 0.005);
  }
  // Outside the regions, or with the radius 0, nothing is added.
  region(4) = region(5) = region(6) = region(7) = 1;
  folds = fit::fold_edges(p, region, 0.005, mesh_edges);
  for (const auto& e : folds) CHECK(e.second < 4);
  CHECK(fit::fold_edges(p, Eigen::VectorXd::Zero(8), 0, mesh_edges).empty());
}
