#include "model/synthesis.h"

#include <cmath>

#include "common/errors.h"
#include "common/random.h"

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
  if (weights.cols() > m.component_count()) throw_usage("more weights than the model has components");
  BodyMatrix out = weights * m.components.leftCols(weights.cols()).transpose();
  out.rowwise() += m.mean.transpose();
  return out;
}

mesh::Points morph(const mesh::Points& a, const mesh::Points& b, double t) {
  if (a.rows() != b.rows()) throw_usage("morphing needs two bodies in one topology (" + std::to_string(a.rows()) + " and " +
                                        std::to_string(b.rows()) + " vertices)");
  return (1 - t) * a + t * b;
}

}  // namespace bodyspace::model
