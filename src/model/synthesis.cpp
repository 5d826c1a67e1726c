#include "model/synthesis.h"

#include <cmath>

#include "common/errors.h"
#include "common/random.h"

extern "C" void dgemm_(const char* ta, const char* tb, const int* m, const int* n, const int* k, const double* alpha,
                       const double* a, const int* lda, const double* b, const int* ldb, const double* beta, double* c, const int* ldc);

namespace bodyspace::model {

Eigen::MatrixXd sample_weights(const ShapeModel& m, const SynthesisOptions& o) {
  if (o.count < 0) throw_usage("--count must be >= 0");
  if (o.truncate_sigma < 0) throw_usage("--truncate must be >= 0");
  const int k = o.components > 0 ? std::min(o.components, m.component_count()) : m.component_count();
  Eigen::MatrixXd w(o.count, k);
  Random rng(o.seed);
  for (int i = 0; i < o.count; ++i)
    for (int j = 0; j < k; ++j) {
      double z = rng.normal(0, 1);
      if (o.truncate_sigma > 0)
        while (std::abs(z) > o.truncate_sigma) z = rng.normal(0, 1);
      w(i, j) = z * std::sqrt(m.variances(j));
    }
  return w;
}

BodyMatrix synthesize(const ShapeModel& m, const Eigen::MatrixXd& weights) {
  BodyMatrix out;
  synthesize_into(m, weights, out);
  return out;
}

void synthesize_into(const ShapeModel& m, const Eigen::MatrixXd& weights, BodyMatrix& out) {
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
