#include "model/shape_model.h"

#include <cmath>
#include <cstring>

#include <Eigen/Eigenvalues>
#include <Spectra/MatOp/DenseSymMatProd.h>
#include <Spectra/SymEigsSolver.h>

#include "common/errors.h"
#include "model/blas.h"


namespace bodyspace::model {

namespace {
// G = Xc Xc^T for the centred rows, read in place: a row-major m x d matrix is, in memory,
// the column-major d x m matrix BLAS takes as A^T.
Eigen::MatrixXd gram_of_centred(const body::BodyMatrix& xc) {
  const auto m = xc.rows(), d = xc.cols();
  Eigen::MatrixXd g(m, m);
  const int n = static_cast<int>(m), k = static_cast<int>(d), lda = static_cast<int>(d), ldc = static_cast<int>(m);
  const double one = 1, zero = 0;
  dsyrk_("L", "T", &n, &k, &one, xc.data(), &lda, &zero, g.data(), &ldc);
  g.triangularView<Eigen::StrictlyUpper>() = g.transpose();
  return g;
}
}  // namespace

Eigen::MatrixXd centred_gram(const body::BodyMatrix& bodies, Eigen::VectorXd& mean) {
  mean = bodies.colwise().mean().transpose();
  body::BodyMatrix xc = bodies;
  xc.rowwise() -= mean.transpose();
  return gram_of_centred(xc);
}

body::ShapeModel build_model(const body::BodyMatrix& bodies, const PcaOptions& o) {
  body::BodyMatrix copy = bodies;
  return build_model_in_place(copy, o);
}

body::ShapeModel build_model_in_place(body::BodyMatrix& bodies, const PcaOptions& o, Eigen::MatrixXd* training_weights) {
  const auto m = bodies.rows(), d = bodies.cols();
  if (m < 2) throw_usage("a shape model needs at least 2 bodies, got " + std::to_string(m));
  if (d % 3 != 0 || d == 0) throw_usage("bodies must be 3n coordinates");
  if (!bodies.allFinite()) throw_usage("a body has a coordinate that is not a finite number");
  const int max_k = static_cast<int>(std::min<Eigen::Index>(m - 1, d));
  if (o.components < 0 || o.components > max_k)
    throw_usage(std::to_string(o.components) + " components asked of " + std::to_string(m) + " bodies: at most " +
                std::to_string(max_k) + " (one fewer than the bodies)");
  if (o.components == 0 && !(o.variance_fraction > 0 && o.variance_fraction <= 1))
    throw_usage("the variance fraction must lie in (0, 1]");
  body::ShapeModel model;
  model.training_count = static_cast<int>(m);
  model.mean = bodies.colwise().mean().transpose();
  bodies.rowwise() -= model.mean.transpose();  // centred in place: no second 3n x m copy
  const Eigen::MatrixXd g = gram_of_centred(bodies);
  model.total_variance = g.trace() / static_cast<double>(m - 1);
  // The eigenpairs of G: Spectra for a few leading ones of a large G; all of them (dense)
  // when k is a large share of m or chosen by variance fraction.
  Eigen::VectorXd lambda;
  Eigen::MatrixXd v;
  const int k_req = o.components;
  if (k_req > 0 && 2 * k_req + 1 < m) {
    Spectra::DenseSymMatProd<double> op(g);
    Spectra::SymEigsSolver<Spectra::DenseSymMatProd<double>> eigs(op, k_req, std::min<Eigen::Index>(m, 2 * k_req + 1));
    eigs.init();
    eigs.compute(Spectra::SortRule::LargestAlge, 1000, 1e-12);
    if (eigs.info() != Spectra::CompInfo::Successful) throw_internal("PCA: Spectra did not converge");
    lambda = eigs.eigenvalues();
    v = eigs.eigenvectors();
  } else {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(g);
    lambda = es.eigenvalues().reverse();
    v = es.eigenvectors().rowwise().reverse();
    int k = k_req;
    if (k == 0) {
      const double total = lambda.head(max_k).sum();
      double kept = 0;
      for (k = 0; k < max_k && kept < o.variance_fraction * total * (1 - 1e-12); ++k) kept += lambda(k);
      k = std::max(k, 1);
    }
    lambda = lambda.head(k).eval();
    v = v.leftCols(k).eval();
  }
  const int k = static_cast<int>(lambda.size());
  for (int i = 0; i < k; ++i)
    if (!(lambda(i) > 1e-18 * std::max(1.0, g.trace())))
      throw_usage("the bodies span only " + std::to_string(i) + " directions: " + std::to_string(k) + " components are too many");
  // U = Xc^T V diag(1/sqrt(lambda)): one GEMM of the centred data (d x m, in place) by V (m x k).
  model.components.resize(d, k);
  {
    const int dd = static_cast<int>(d), mm = static_cast<int>(m), kk = k;
    const double one = 1, zero = 0;
    dgemm_("N", "N", &dd, &kk, &mm, &one, bodies.data(), &dd, v.data(), &mm, &zero, model.components.data(), &dd);
  }
  // The training bodies' own weights: Xc U = G V Lambda^-1/2 = V Lambda^1/2.
  if (training_weights) *training_weights = v * lambda.cwiseSqrt().asDiagonal();
  for (int i = 0; i < k; ++i) model.components.col(i) /= std::sqrt(lambda(i));
  model.variances = lambda / static_cast<double>(m - 1);
  return model;
}

}  // namespace bodyspace::model
