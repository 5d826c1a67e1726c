#include "app/model_building.h"

#include <nlohmann/json.hpp>

#include "app/member_bodies.h"
#include "app/sound_fits.h"
#include "common/errors.h"
#include "common/stopwatch.h"
#include "common/table.h"
#include "model/evaluation.h"
#include "model/features.h"
#include "store/catalogue.h"
#include "store/models.h"

namespace bodyspace::app {

std::string ModelSpec::options_json() const {
  nlohmann::json how = nlohmann::json::object();
  if (components) how["components"] = *components;
  if (variance) how["variance"] = *variance;
  how["features"] = features;
  how["pose"] = pose == Pose::unposed ? "unposed" : "as fitted";
  return how.dump();
}

model::PcaOptions ModelSpec::pca_options() const {
  model::PcaOptions o;
  if (components) o.components = *components;
  if (variance) o.variance_fraction = *variance;
  o.method = pca_method;
  o.oversampling = oversampling;
  o.power_iterations = power_iterations;
  o.seed = seed;
  o.progress = progress;
  return o;
}

std::string ModelSpec::pose_description() const {
  return pose == Pose::unposed ? "unposed to the template's rest pose" : "as fitted (poses left in)";
}

bool options_unposed(const std::string& options_json) {
  try {
    return nlohmann::json::parse(options_json).value("pose", std::string()) == "unposed";
  } catch (const nlohmann::json::exception&) {
    return false;
  }
}

std::string model_pose_description(const std::string& options_json) {
  ModelSpec spec;
  spec.pose = options_unposed(options_json) ? ModelSpec::Pose::unposed : ModelSpec::Pose::as_fitted;
  return spec.pose_description();
}

std::string model_pca_description(const std::string& options_json) {
  try {
    const nlohmann::json how = nlohmann::json::parse(options_json);
    if (how.contains("pca") && how["pca"].contains("described")) return how["pca"]["described"].get<std::string>();
  } catch (const nlohmann::json::exception&) {
  }
  return model::describe_pca_method(model::PcaMethod::gram, {});
}

std::string ComponentChoice::description() const {
  return std::to_string(components) + " components: leave-one-out generalisation " + fixed(error_mm, 2) + " mm, within 1 mm or 5 % of the lowest (" +
         fixed(best_error_mm, 2) + " mm at k = " + std::to_string(best_at) + ")";
}

ComponentChoice choose_components(const model::BodySource& bodies) {
  const auto m = bodies.count();
  if (m < 4) throw_usage("a model needs at least 4 bodies to choose its component count, got " + std::to_string(m));
  // Up to 200 bodies, drawn evenly: the leave-one-out evaluation costs m eigen decompositions of m x m.
  constexpr Eigen::Index kMaxEvaluated = 200;
  body::BodyMatrix some;
  if (m > kMaxEvaluated) {
    some.resize(kMaxEvaluated, bodies.dimension());
    body::BodyMatrix one;
    for (Eigen::Index i = 0; i < kMaxEvaluated; ++i) {
      bodies.read(i * m / kMaxEvaluated, 1, one);
      some.row(i) = one.row(0);
    }
  } else {
    some = model::read_all(bodies);
  }
  model::EvaluationOptions eo;
  eo.max_components = static_cast<int>(std::min<Eigen::Index>(some.rows() - 2, 60));
  eo.samples = 0;
  const model::Evaluation e = model::evaluate_model(some, eo);
  ComponentChoice c;
  c.best_error_mm = e.generalisation_mm.front();
  for (size_t i = 0; i < e.k.size(); ++i)
    if (e.generalisation_mm[i] < c.best_error_mm) c.best_error_mm = e.generalisation_mm[i], c.best_at = e.k[i];
  if (c.best_at == 0) c.best_at = e.k.front();
  for (size_t i = 0; i < e.k.size(); ++i)
    if (e.generalisation_mm[i] <= c.best_error_mm + std::max(0.05 * c.best_error_mm, 1.0)) {
      c.components = e.k[i];
      c.error_mm = e.generalisation_mm[i];
      break;
    }
  return c;
}

std::string ModelSpec::pca_description() const {
  if (components) return std::to_string(*components) + " components";
  if (!variance) return "the fewest components whose leave-one-out generalisation error is within 1 mm or 5 % of the lowest";
  return "the fewest components that keep " + fixed(100 * variance.value_or(0.95), 1) + " % of the variance";
}

BuiltModel build_model_where(store::Connection& writer, const Conditions& conditions, const std::string& where, const ModelSpec& spec,
                             bool skip_damaged, std::vector<store::DamagedFit>& skipped) {
  const std::vector<std::int64_t> ids = sound_fits(writer, conditions.fit_ids_where(where), skip_damaged, skipped);
  store::Selection selection = store::read_selection(writer, ids, spec.features);
  ModelMembers members;
  members.template_id = selection.template_id;
  members.fit_ids = std::move(selection.fit_ids);
  members.features = std::move(selection.features);
  return build_model(writer, spec, std::move(members));
}

BuiltModel build_model(store::Connection& writer, const ModelSpec& spec, ModelMembers members) {
  const SteadyTime t0 = now();
  BuiltModel out;
  const bool exists = store::model_exists(writer, spec.name);
  if (exists && spec.if_exists == ModelSpec::IfExists::keep) return out;
  if (exists && spec.if_exists == ModelSpec::IfExists::fail)
    throw_usage("a model named '" + spec.name + "' exists (replace it, or drop it first)");
  if (members.features.rows() != members.count() || members.features.cols() != static_cast<Eigen::Index>(spec.features.size()))
    throw_internal("build_model: the features do not match the members or the spec");
  const bool unposed = spec.pose == ModelSpec::Pose::unposed;
  MemberBodies bodies = members.payloads.empty()
                            ? MemberBodies(writer, members.template_id, members.fit_ids, unposed)
                            : MemberBodies(writer, members.template_id, std::move(members.payloads), std::move(members.raw),
                                           members.fit_ids, unposed);
  out.poses_estimated = bodies.prepare_poses(writer, spec.progress);
  model::PcaOptions o = spec.pca_options();
  // With under 4 bodies there is nothing to leave out: the PCA's own rule (and its errors) apply.
  if (!spec.components && !spec.variance && bodies.count() >= 4) {
    out.chosen = choose_components(bodies);
    o.components = out.chosen->components;
  }
  store::StoredModel m;
  m.name = spec.name;
  m.selection = spec.selection;
  m.template_id = members.template_id;
  m.members = std::move(members.fit_ids);
  m.options_json = spec.options_json();
  if (out.chosen) {
    nlohmann::json how = nlohmann::json::parse(m.options_json);
    how["components_chosen_by"] = out.chosen->description();
    m.options_json = how.dump();
  }
  out.bodies = bodies.count();
  model::PcaResult pca = model::principal_components(bodies, o, true);
  out.method = pca.method;
  out.method_description = model::describe_pca_method(pca.method, o);
  {
    nlohmann::json how = nlohmann::json::parse(m.options_json);
    how["pca"] = {{"method", model::pca_method_name(pca.method)}, {"described", out.method_description}};
    if (pca.method == model::PcaMethod::randomized) {
      how["pca"]["oversampling"] = o.oversampling;
      how["pca"]["power_iterations"] = o.power_iterations;
      how["pca"]["seed"] = o.seed;
    }
    m.options_json = how.dump();
  }
  m.model = std::move(pca.model);
  if (!spec.features.empty()) m.features = model::fit_feature_map(pca.training_weights, members.features, spec.features);
  {
    store::Transaction tx(writer);
    if (store::model_exists(writer, spec.name)) store::drop_model(writer, spec.name);  // replacing it
    store::save_model(writer, m);
    tx.commit();
  }
  out.stored = true;
  out.components = m.model.component_count();
  out.variance_explained = m.model.total_variance > 0 ? m.model.variances.sum() / m.model.total_variance : 1;
  if (m.features) out.feature_r2.assign(m.features->r2.data(), m.features->r2.data() + m.features->r2.size());
  out.seconds = seconds_since(t0);
  return out;
}

}  // namespace bodyspace::app
