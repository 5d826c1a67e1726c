#include "fit/fast_solver.h"

#include <Eigen/CholmodSupport>
#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>

#include "common/errors.h"
#include "common/stopwatch.h"

namespace bodyspace::fit {

struct QuadraticSolver::Impl {
  mesh::Points source;
  std::vector<std::pair<int, int>> edges;
  std::vector<std::vector<int>> blocks;  // per block column j: sorted block rows (j and its neighbours)
  Eigen::SparseMatrix<double> A;         // full symmetric pattern, dense 4x4 blocks
  Eigen::CholmodSimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower> factor;
  bool factored = false;  // `factor` holds the factor of A for these term weights
  double factored_terms[3] = {0, 0, 0};

  void add_block(int i, int j, const Eigen::Matrix4d& m) {
    double* v = A.valuePtr();
    const auto& col = blocks[static_cast<size_t>(j)];
    const auto slot = static_cast<size_t>(std::lower_bound(col.begin(), col.end(), i) - col.begin());
    for (int c = 0; c < 4; ++c) {
      double* base = v + A.outerIndexPtr()[4 * j + c] + 4 * slot;
      for (int r = 0; r < 4; ++r) base[r] += m(r, c);
    }
  }
};

QuadraticSolver::QuadraticSolver(int vertex_count, const std::vector<std::pair<int, int>>& edges)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.edges = edges;
  const int n = vertex_count;
  s.source = mesh::Points::Zero(n, 3);
  s.blocks.assign(static_cast<size_t>(n), {});
  for (int i = 0; i < n; ++i) s.blocks[static_cast<size_t>(i)].push_back(i);
  for (const auto& [i, j] : edges) {
    s.blocks[static_cast<size_t>(i)].push_back(j);
    s.blocks[static_cast<size_t>(j)].push_back(i);
  }
  size_t nnz = 0;
  for (auto& col : s.blocks) {
    std::sort(col.begin(), col.end());
    col.erase(std::unique(col.begin(), col.end()), col.end());
    nnz += 16 * col.size();
  }
  // Build the compressed pattern directly: column 4j+c holds rows 4i..4i+3 of each block i.
  s.A.resize(4 * n, 4 * n);
  s.A.reserve(static_cast<Eigen::Index>(nnz));
  std::vector<int> outer(static_cast<size_t>(4 * n) + 1, 0), inner;
  inner.reserve(nnz);
  for (int j = 0; j < n; ++j)
    for (int c = 0; c < 4; ++c) {
      for (int i : s.blocks[static_cast<size_t>(j)])
        for (int r = 0; r < 4; ++r) inner.push_back(4 * i + r);
      outer[static_cast<size_t>(4 * j + c) + 1] = static_cast<int>(inner.size());
    }
  s.A = Eigen::SparseMatrix<double>(4 * n, 4 * n);
  s.A.resizeNonZeros(static_cast<Eigen::Index>(inner.size()));
  std::copy(outer.begin(), outer.end(), s.A.outerIndexPtr());
  std::copy(inner.begin(), inner.end(), s.A.innerIndexPtr());
  std::fill(s.A.valuePtr(), s.A.valuePtr() + inner.size(), 0.0);
  // The symbolic analysis (AMD ordering, elimination tree: 0.2 s on the 13380-vertex
  // template) reads the pattern alone, so it is done here, with the registration's
  // preparation (which a markerless fit runs on the other core during the search), rather
  // than at the first solve.
  s.factor.analyzePattern(s.A);
}

QuadraticSolver::~QuadraticSolver() = default;

void QuadraticSolver::reset(const mesh::Points& source) {
  if (source.rows() != impl_->source.rows())
    throw_internal("QuadraticSolver::reset: " + std::to_string(source.rows()) + " source vertices for a pattern of " +
                   std::to_string(impl_->source.rows()));
  impl_->source = source;
  impl_->factored = false;
}

Transforms QuadraticSolver::solve(const std::vector<PointTerm>& data, const std::vector<PointTerm>& markers,
                                  double alpha, double beta, double gamma, SolveTimes* times, bool targets_only) {
  Impl& s = *impl_;
  const auto n = static_cast<int>(s.source.rows());
  auto t0 = now();
  const bool refactor = !targets_only || !s.factored || s.factored_terms[0] != alpha || s.factored_terms[1] != beta ||
                        s.factored_terms[2] != gamma;
  if (refactor) std::fill(s.A.valuePtr(), s.A.valuePtr() + s.A.nonZeros(), 0.0);
  Transforms B = Transforms::Zero(4 * n, 3);
  auto add_constraints = [&](const std::vector<PointTerm>& cs, double scale) {
    if (scale == 0) return;
    for (const PointTerm& c : cs) {
      const double w = scale * c.weight;
      if (w == 0) continue;
      Eigen::Vector4d a[3];
      for (int k = 0; k < c.count; ++k) a[k] = lever(c, k, s.source);
      for (int k1 = 0; k1 < c.count; ++k1) {
        if (refactor)
          for (int k2 = 0; k2 < c.count; ++k2) s.add_block(c.vertex[k1], c.vertex[k2], w * a[k1] * a[k2].transpose());
        B.block<4, 3>(4 * c.vertex[k1], 0) += w * a[k1] * c.target;
      }
    }
  };
  add_constraints(data, alpha);
  add_constraints(markers, gamma);
  // A whisper of Tikhonov regularisation towards the identity keeps A definite where a
  // component has neither data nor markers; it does not move a well-posed solution.
  const double eps = 1e-9 * beta;
  for (int i = 0; i < n; ++i) B.block<3, 3>(4 * i, 0) += eps * Eigen::Matrix3d::Identity();
  if (refactor) {
    const Eigen::Matrix4d I = Eigen::Matrix4d::Identity();
    for (const auto& [i, j] : s.edges) {
      s.add_block(i, i, beta * I);
      s.add_block(j, j, beta * I);
      s.add_block(i, j, -beta * I);
      s.add_block(j, i, -beta * I);
    }
    for (int i = 0; i < n; ++i) s.add_block(i, i, eps * I);
  }
  if (times) times->assembly_s += seconds_since(t0);
  if (refactor) {
    t0 = now();
    s.factor.factorize(s.A);
    if (s.factor.info() != Eigen::Success)
      throw_internal("registration: the normal equations are not positive definite");
    s.factored = true;
    s.factored_terms[0] = alpha;
    s.factored_terms[1] = beta;
    s.factored_terms[2] = gamma;
    if (times) {
      times->factorize_s += seconds_since(t0);
      ++times->factorizations;
    }
  }
  t0 = now();
  Transforms X = s.factor.solve(B);
  if (times) times->solve_s += seconds_since(t0);
  return X;
}

}  // namespace bodyspace::fit
