// New individuals from a model (Allen et al. 2003, section 4.1): PCA weights drawn from the
// model's Gaussian, optionally truncated at c standard deviations; and morphs between bodies.
#pragma once
#include <cstdint>

#include "model/shape_model.h"

namespace bodyspace::model {

struct SynthesisOptions {
  int count = 1;
  std::uint64_t seed = 1;
  double truncate_sigma = 0;  ///< > 0: each weight redrawn until within this many sigma
  int components = 0;         ///< 0: all of the model's
};

/// count x k weights (seeded: the same seed gives the same weights).
Eigen::MatrixXd sample_weights(const ShapeModel& m, const SynthesisOptions& o);
/// count x 3n bodies: mean + U w for each row of the weights (one matrix product).
BodyMatrix synthesize(const ShapeModel& m, const Eigen::MatrixXd& weights);
/// The same into `out`, reusing its memory when the size matches (for many blocks).
void synthesize_into(const ShapeModel& m, const Eigen::MatrixXd& weights, BodyMatrix& out);

/// (1 - t) a + t b, vertex by vertex (t may lie outside [0, 1] to extrapolate).
mesh::Points morph(const mesh::Points& a, const mesh::Points& b, double t);

}  // namespace bodyspace::model
