// What `bodyspace model show`, `synthesize` and `evaluate` compute from a stored model, so that
// the CLI only parses and prints: the model's spread per component, random bodies written as
// files, and the evaluation of its members (an even sample of them).
#pragma once
#include <cstddef>
#include <filesystem>
#include <vector>

#include "model/evaluation.h"
#include "model/synthesis.h"
#include "store/models.h"

namespace bodyspace::app {

struct ComponentSpread {
  std::vector<double> sigma_vertex_rms_mm;  ///< per component: a vertex's RMS displacement at one standard deviation
  std::vector<double> cumulative_variance;  ///< per component: the share of the variance the first k keep
};
ComponentSpread component_spread(const store::StoredModel& m);

/// Writes `options.count` random bodies of the model as dir/synth_0001.ply, ...; returns how many.
long write_random_bodies(const store::Connection& db, const store::StoredModel& m, const model::SynthesisOptions& options,
                         const std::filesystem::path& dir);

struct MemberEvaluation {
  model::Evaluation evaluation;
  std::size_t evaluated = 0;  ///< members evaluated: all, or an even sample of `max_bodies`
};
/// The model's members as the model saw them (unposed when it was built so; poses that are not
/// stored are estimated and stored on `db`), an even sample of them beyond `max_bodies`,
/// evaluated by model::evaluate_model (read block by block into the Gram matrix).
MemberEvaluation evaluate_members(store::Connection& db, const store::StoredModel& m, std::size_t max_bodies,
                                  const model::EvaluationOptions& options);

}  // namespace bodyspace::app
