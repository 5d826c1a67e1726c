#include "model/synthesis.h"

#include <cmath>

#include <Eigen/Eigenvalues>

#include "common/errors.h"
#include "common/random.h"

extern "C" void dgemm_(const char* ta, const char* tb, const int* m, const int* n, const int* k, const double* alpha,
                       const double* a, const int* lda, const double* b, const int* ldb, const double* beta, double* c, const int* ldc);

namespace bodyspace::model {

namespace {
void check(const SynthesisOptions& o) {
  if (o.count < 0) throw_usage("--count must be >= 0");
  if (o.truncate_sigma < 0) throw_usage("--truncate must be >= 0");
}
int components_of(const body::ShapeModel& m, const SynthesisOptions& o) {
  return o.components > 0 ? std::min(o.components, m.component_count()) : m.component_count();
}
}  // namespace

WeightSampler::WeightSampler(const body::ShapeModel& m, const SynthesisOptions& o) : rng_(o.seed), truncate_(o.truncate_sigma) {
  check(o);
  const int k = components_of(m, o);
  mean_ = Eigen::VectorXd::Zero(k);
  scale_ = m.variances.head(k).cwiseSqrt();
  z_.resize(k);
}

WeightSampler::WeightSampler(const body::ShapeModel& m, const body::FeatureMap& f, const Eigen::VectorXd& features, const SynthesisOptions& o)
    : rng_(o.seed), truncate_(o.truncate_sigma), diagonal_(false) {
  check(o);
  if (f.residual_covariance.size() == 0)
    throw_usage("this model keeps no residual covariance (it was built by an older bodyspace); rebuild it to synthesize with features");
  mean_ = weights_for(f, features);
  const auto k = mean_.size();
  if (f.residual_covariance.rows() != k || k > m.component_count()) throw_internal("WeightSampler: feature map and model differ");
  // scale = V sqrt(L): a square root of the (positive semi-definite) residual covariance.
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(f.residual_covariance);
  scale_ = eig.eigenvectors() * eig.eigenvalues().cwiseMax(0).cwiseSqrt().asDiagonal();
  z_.resize(k);
}

double WeightSampler::draw() {
  double z = rng_.normal(0, 1);
  if (truncate_ > 0)
    while (std::abs(z) > truncate_) z = rng_.normal(0, 1);
  return z;
}

void WeightSampler::next(Eigen::Ref<Eigen::VectorXd> out) {
  for (Eigen::Index j = 0; j < z_.size(); ++j) z_(j) = draw();
  if (diagonal_) out = mean_ + scale_.col(0).cwiseProduct(z_);
  else out = mean_ + scale_ * z_;
}

Eigen::MatrixXd sample_weights(const body::ShapeModel& m, const SynthesisOptions& o) {
  WeightSampler s(m, o);
  Eigen::MatrixXd w(o.count, s.components());
  Eigen::VectorXd row(s.components());
  for (int i = 0; i < o.count; ++i) {
    s.next(row);
    w.row(i) = row.transpose();
  }
  return w;
}

body::BodyMatrix synthesize(const body::ShapeModel& m, const Eigen::MatrixXd& weights) {
  body::BodyMatrix out;
  synthesize_into(m, weights, out);
  return out;
}

void synthesize_into(const body::ShapeModel& m, const Eigen::MatrixXd& weights, body::BodyMatrix& out) {
  if (weights.cols() > m.component_count()) throw_usage("more weights than the model has components");
  const auto count = weights.rows(), d = m.mean.size(), k = weights.cols();
  if (out.rows() != count || out.cols() != d) out.resize(count, d);
  if (count == 0) return;
  // out (row-major, count x d) is, in memory, the column-major d x count matrix U W^T: one
  // BLAS GEMM straight into it, each body starting as the mean.
  for (Eigen::Index i = 0; i < count; ++i) out.row(i) = m.mean.transpose();
  if (k == 0) return;
  const int dd = static_cast<int>(d), cc = static_cast<int>(count), kk = static_cast<int>(k), ldw = static_cast<int>(count);
  const double one = 1;
  dgemm_("N", "T", &dd, &cc, &kk, &one, m.components.data(), &dd, weights.data(), &ldw, &one, out.data(), &dd);
}

mesh::Points morph(const mesh::Points& a, const mesh::Points& b, double t) {
  if (a.rows() != b.rows()) throw_usage("morphing needs two bodies in one topology (" + std::to_string(a.rows()) + " and " +
                                        std::to_string(b.rows()) + " vertices)");
  return (1 - t) * a + t * b;
}

}  // namespace bodyspace::model
