// The fast solver: with correspondences fixed, E is quadratic in the transforms, so one
// sparse solve (A X = B, A of size 4n x 4n shared by x, y and z) minimises it exactly.
// The pattern of A (dense 4x4 blocks on the diagonal and on every template edge) depends on
// the template alone, so one solver serves every fit of a registration: CHOLMOD's symbolic
// analysis is done once; A itself changes only with the data weights, so it is refactorised
// only when they are renewed.
//
// The factorisation is CHOLMOD's simplicial LDL^T under its AMD ordering. Measured on the
// 13380-vertex template (53520 unknowns a column, 2 cores): 0.35 s a factorisation, against
// 0.45 s for the supernodal LL^T with one OpenBLAS thread (0.26-0.37 s with two, which then
// take the cores the closest-point threads need); METIS and nested dissection orderings were
// no faster, and a plain AMD without CHOLMOD's choice 5x slower.
#pragma once
#include <memory>
#include <utility>
#include <vector>

#include "fit/energy.h"

namespace bodyspace::fit {

struct SolveTimes {
  double assembly_s = 0, factorize_s = 0, solve_s = 0;
  int factorizations = 0;
};

class QuadraticSolver {
 public:
  /// The pattern over `vertex_count` vertices and the smoothness edges.
  /// \pre every constraint's vertices are equal or joined by an edge in `edges`.
  QuadraticSolver(int vertex_count, const std::vector<std::pair<int, int>>& edges);
  ~QuadraticSolver();
  QuadraticSolver(const QuadraticSolver&) = delete;
  QuadraticSolver& operator=(const QuadraticSolver&) = delete;

  /// The source the transforms act on, for the next solves (a new fit): the factor is
  /// dropped, the symbolic analysis kept. \pre source has vertex_count rows.
  void reset(const mesh::Points& source);

  /// argmin_X alpha*data + beta*smooth + gamma*markers for the given constraints.
  /// `targets_only`: the constraints' vertices and weights (and alpha, beta, gamma) are those
  /// of the previous call and only their targets moved, so A and its factor are reused and
  /// the call is one pair of triangular solves (A is refactorised anyway if the term weights
  /// differ).
  /// \throw Error(internal) when the system is not positive definite (no markers and no data).
  Transforms solve(const std::vector<PointTerm>& data, const std::vector<PointTerm>& markers, double alpha,
                   double beta, double gamma, SolveTimes* times = nullptr, bool targets_only = false);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bodyspace::fit
