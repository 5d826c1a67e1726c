// The one point term of every fit in bodyspace. The registration's data and marker terms
// (fit/) and the articulated body's scan and marker terms (match/) are all this: a point of
// the body (one vertex, or a blend of up to three with barycentric coefficients) drawn to a
// target, at the cost
//
//     || A (x - target) ||^2,   A = sqrt(weight) * (n n^T + tangential (I - n n^T))
//
// where n is the target surface's unit normal. With no normal (n = 0) the term is isotropic,
// A = sqrt(weight) I: what the registration's solvers take (its normal equations keep the
// three coordinates apart, which an anisotropic term would couple).
#pragma once
#include <Eigen/Core>

namespace bodyspace::fit {

struct PointTerm {
  int count = 1;                    ///< used entries of vertex/coeff (1..3)
  int vertex[3] = {0, 0, 0};
  double coeff[3] = {1, 0, 0};      ///< barycentric coefficients of the vertices
  Eigen::RowVector3d target = Eigen::RowVector3d::Zero();
  double weight = 1;
  Eigen::RowVector3d normal = Eigen::RowVector3d::Zero();  ///< unit; zero: isotropic
  double tangential = 1;            ///< the pull along the surface against the pull across it

  bool isotropic() const { return tangential == 1 || normal.isZero(); }
  /// A, so that the cost is ||A (x - target)||^2.
  Eigen::Matrix3d metric() const;
};

/// A marker: a vertex drawn to a point with the given noise, cost ||x - p||^2 / sigma^2.
PointTerm marker_term(int vertex, const Eigen::Vector3d& position, double sigma_m);

/// A surface point: point-to-plane with a weaker tangential pull, scaled by 1 / sigma.
PointTerm surface_term(const int* vertices, const double* coeffs, int count, const Eigen::Vector3d& target,
                       const Eigen::Vector3d& normal, double sigma_m, double tangential);

}  // namespace bodyspace::fit
