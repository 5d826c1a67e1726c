#include "fit/flip_guard.h"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "common/errors.h"
#include "mesh/geometry.h"

namespace bodyspace::fit {

std::vector<int> flipped_triangles(const mesh::Points& deformed, const mesh::Triangles& triangles,
                                   const mesh::Points& source_normals) {
  const mesh::Points nf = mesh::face_normals(deformed, triangles);
  std::vector<int> out;
  for (Eigen::Index f = 0; f < nf.rows(); ++f)
    if (nf.row(f).dot(source_normals.row(f)) < 0) out.push_back(static_cast<int>(f));
  return out;
}

void grow_mask(const mesh::Adjacency& adjacency, int rings, std::vector<char>& mask) {
  for (int ring = 0; ring < rings; ++ring) {
    std::vector<char> next = mask;
    for (size_t v = 0; v < mask.size(); ++v)
      if (mask[v])
        for (int k = adjacency.offsets[v]; k < adjacency.offsets[v + 1]; ++k) next[static_cast<size_t>(adjacency.neighbors[static_cast<size_t>(k)])] = 1;
    mask.swap(next);
  }
}

int mask_around(const mesh::Triangles& mesh_triangles, const mesh::Adjacency& adjacency, const std::vector<int>& triangles,
                int rings, std::vector<char>& masked) {
  std::vector<char> reach(masked.size(), 0);
  for (int f : triangles)
    for (int k = 0; k < 3; ++k) reach[static_cast<size_t>(mesh_triangles(f, k))] = 1;
  grow_mask(adjacency, rings, reach);
  int added = 0;
  for (size_t v = 0; v < masked.size(); ++v)
    if (reach[v] && !masked[v]) masked[v] = 1, ++added;
  return added;
}

void solve_subset(const mesh::Points& source, const std::vector<std::pair<int, int>>& edges,
                  const std::vector<PointTerm>& data, double alpha, const std::vector<PointTerm>& markers,
                  double beta, double gamma, const std::vector<char>& masked, Transforms& X) {
  const auto n = static_cast<int>(source.rows());
  std::vector<int> index(static_cast<size_t>(n), -1);
  int m = 0;
  for (int v = 0; v < n; ++v)
    if (masked[static_cast<size_t>(v)]) index[static_cast<size_t>(v)] = m++;
  if (m == 0) return;
  // The same normal equations as the fast solver's, restricted to the masked unknowns; terms
  // on held transforms move to the right-hand side.
  std::vector<Eigen::Triplet<double>> triplets;
  Transforms B = Transforms::Zero(4 * m, 3);
  auto add_block = [&](int i, int j, const Eigen::Matrix4d& a) {
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c)
        if (a(r, c) != 0) triplets.emplace_back(4 * i + r, 4 * j + c, a(r, c));
  };
  const Eigen::Matrix4d I = Eigen::Matrix4d::Identity();
  for (const auto& [i, j] : edges) {
    const int a = index[static_cast<size_t>(i)], b = index[static_cast<size_t>(j)];
    if (a < 0 && b < 0) continue;
    if (a >= 0) add_block(a, a, beta * I);
    if (b >= 0) add_block(b, b, beta * I);
    if (a >= 0 && b >= 0) {
      add_block(a, b, -beta * I);
      add_block(b, a, -beta * I);
    } else if (a >= 0) {
      B.block<4, 3>(4 * a, 0) += beta * X.block<4, 3>(4 * j, 0);
    } else {
      B.block<4, 3>(4 * b, 0) += beta * X.block<4, 3>(4 * i, 0);
    }
  }
  auto add_constraints = [&](const std::vector<PointTerm>& constraints, double scale) {
    if (scale == 0) return;
    for (const PointTerm& c : constraints) {
      if (c.weight == 0) continue;
      Eigen::RowVector3d target = c.target;
      bool touches = false;
      for (int k = 0; k < c.count; ++k) {
        if (index[static_cast<size_t>(c.vertex[k])] >= 0) {
          touches = true;
          continue;
        }
        target -= lever(c, k, source).transpose() * X.block<4, 3>(4 * c.vertex[k], 0);
      }
      if (!touches) continue;
      const double w = scale * c.weight;
      for (int k1 = 0; k1 < c.count; ++k1) {
        const int a = index[static_cast<size_t>(c.vertex[k1])];
        if (a < 0) continue;
        const Eigen::Vector4d h1 = lever(c, k1, source);
        for (int k2 = 0; k2 < c.count; ++k2)
          if (const int b = index[static_cast<size_t>(c.vertex[k2])]; b >= 0) add_block(a, b, w * h1 * lever(c, k2, source).transpose());
        B.block<4, 3>(4 * a, 0) += w * h1 * target;
      }
    }
  };
  add_constraints(data, alpha);
  add_constraints(markers, gamma);
  // The fast solver's whisper of regularisation towards the identity, for a masked island
  // with no held neighbour.
  const double eps = 1e-9 * beta;
  for (int a = 0; a < m; ++a) {
    add_block(a, a, eps * I);
    B.block<3, 3>(4 * a, 0) += eps * Eigen::Matrix3d::Identity();
  }
  Eigen::SparseMatrix<double> A(4 * m, 4 * m);
  A.setFromTriplets(triplets.begin(), triplets.end());
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
  if (ldlt.info() != Eigen::Success) throw_internal("flip guard: the region's equations are not positive definite");
  const Transforms Y = ldlt.solve(B);
  for (int v = 0; v < n; ++v)
    if (const int a = index[static_cast<size_t>(v)]; a >= 0) X.block<4, 3>(4 * v, 0) = Y.block<4, 3>(4 * a, 0);
}

}  // namespace bodyspace::fit
