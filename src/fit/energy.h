// The registration energy over per-vertex affine transforms (Allen et al. 2003, eq. 1-4):
// E = alpha*Ed + beta*Es + gamma*Em, each term a small piece with its value and gradient.
//
// Unknowns X: 4n x 3, rows 4i..4i+3 hold vertex i's transform T_i transposed, so that the
// deformed vertex is p_i = [v_i 1] X_i (a row). Data and marker terms are both sums of
// point terms (fit/point_term.h; isotropic here) w * || sum_k b_k [v_jk 1] X_jk - t ||^2 (one
// vertex at full resolution; a barycentric blend of three where a landmark falls inside a
// coarse triangle).
#pragma once
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "fit/point_term.h"
#include "mesh/mesh.h"

namespace bodyspace::fit {

using Transforms = Eigen::Matrix<double, Eigen::Dynamic, 3>;  // 4n x 3

/// The k-th vertex's share of a constraint's deformed point: the point is
/// sum_k lever(c, k, source)^T X_k, with lever = coeff_k [v_k 1] (the normal equations' rows).
inline Eigen::Vector4d lever(const PointTerm& c, int k, const mesh::Points& source) {
  return c.coeff[k] * Eigen::Vector4d(source(c.vertex[k], 0), source(c.vertex[k], 1), source(c.vertex[k], 2), 1.0);
}

/// Identity transforms for n vertices.
Transforms identity_transforms(int n);

/// p_i = [v_i 1] X_i for every vertex.
mesh::Points apply_transforms(const mesh::Points& source, const Transforms& X);

/// sum_c w_c ||residual_c||^2 and, when `gradient` is given, adds its gradient (4n x 3).
double constraint_energy(const std::vector<PointTerm>& constraints, const mesh::Points& source, const Transforms& X,
                         Transforms* gradient, double scale = 1.0);

/// Es = sum over edges ||X_i - X_j||_F^2 and, when `gradient` is given, adds scale * its gradient.
double smoothness_energy(const std::vector<std::pair<int, int>>& edges, const Transforms& X, Transforms* gradient,
                         double scale = 1.0);

/// The three terms' values.
struct EnergyTerms {
  double data = 0, smooth = 0, markers = 0;
  double total(double alpha, double beta, double gamma) const { return alpha * data + beta * smooth + gamma * markers; }
};

}  // namespace bodyspace::fit
