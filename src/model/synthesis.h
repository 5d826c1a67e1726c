// New individuals from a model (Allen et al. 2003, section 4.1): PCA weights drawn from the
// model's Gaussian, optionally truncated at c standard deviations; and morphs between bodies.
#pragma once
#include <cstdint>

#include "common/random.h"
#include "model/features.h"
#include "model/shape_model.h"

namespace bodyspace::model {

struct SynthesisOptions {
  int count = 1;
  std::uint64_t seed = 1;
  double truncate_sigma = 0;  ///< > 0: each weight redrawn until within this many sigma
  int components = 0;         ///< 0: all of the model's
};

/// count x k weights (seeded: the same seed gives the same weights).
Eigen::MatrixXd sample_weights(const body::ShapeModel& m, const SynthesisOptions& o);

/// Draws weights one body at a time (for streams of any length): unconditioned, the same
/// sequence sample_weights gives; conditioned on features (section 4.2), the map's
/// prediction M [f; 1] plus a draw of what people of those features differ by (the
/// residual covariance of the map), so that the bodies vary but keep the features.
class WeightSampler {
 public:
  WeightSampler(const body::ShapeModel& m, const SynthesisOptions& o);
  /// \throw Error(usage) when the map keeps no residual covariance (an older model).
  WeightSampler(const body::ShapeModel& m, const body::FeatureMap& f, const Eigen::VectorXd& features, const SynthesisOptions& o);
  int components() const { return static_cast<int>(scale_.rows()); }
  /// The next body's k weights into `out` (size components()).
  void next(Eigen::Ref<Eigen::VectorXd> out);

 private:
  double draw();
  Random rng_;
  double truncate_ = 0;
  Eigen::VectorXd mean_;   // k
  Eigen::MatrixXd scale_;  // k x k: weights = mean + scale z (diagonal when unconditioned)
  bool diagonal_ = true;
  Eigen::VectorXd z_;
};
/// count x 3n bodies: mean + U w for each row of the weights (one matrix product).
body::BodyMatrix synthesize(const body::ShapeModel& m, const Eigen::MatrixXd& weights);
/// The same into `out`, reusing its memory when the size matches (for many blocks).
void synthesize_into(const body::ShapeModel& m, const Eigen::MatrixXd& weights, body::BodyMatrix& out);

/// (1 - t) a + t b, vertex by vertex (t may lie outside [0, 1] to extrapolate).
mesh::Points morph(const mesh::Points& a, const mesh::Points& b, double t);

}  // namespace bodyspace::model
