#include "app/model_building.h"

#include <nlohmann/json.hpp>

#include "common/errors.h"
#include "common/stopwatch.h"
#include "common/table.h"
#include "common/parallel.h"
#include "common/random.h"
#include "match/body_pose.h"
#include "model/evaluation.h"
#include "model/features.h"
#include "store/catalogue.h"
#include "store/models.h"
#include "store/poses.h"

namespace bodyspace::app {

std::string ModelSpec::options_json() const {
  nlohmann::json how = nlohmann::json::object();
  if (components) how["components"] = *components;
  if (variance) how["variance"] = *variance;
  how["features"] = features;
  how["pose"] = pose == Pose::unposed ? "unposed" : "as fitted";
  return how.dump();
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

std::string ComponentChoice::description() const {
  return std::to_string(components) + " components: leave-one-out generalisation " + fixed(error_mm, 2) + " mm, within 1 mm or 5 % of the lowest (" +
         fixed(best_error_mm, 2) + " mm at k = " + std::to_string(best_at) + ")";
}

ComponentChoice choose_components(const model::BodyMatrix& bodies) {
  const auto m = bodies.rows();
  if (m < 4) throw_usage("a model needs at least 4 bodies to choose its component count, got " + std::to_string(m));
  // Up to 200 bodies, drawn evenly: the leave-one-out evaluation costs m eigen decompositions of m x m.
  constexpr Eigen::Index kMaxEvaluated = 200;
  model::BodyMatrix some;
  const model::BodyMatrix* use = &bodies;
  if (m > kMaxEvaluated) {
    some.resize(kMaxEvaluated, bodies.cols());
    for (Eigen::Index i = 0; i < kMaxEvaluated; ++i) some.row(i) = bodies.row(i * m / kMaxEvaluated);
    use = &some;
  }
  model::EvaluationOptions eo;
  eo.max_components = static_cast<int>(std::min<Eigen::Index>(use->rows() - 2, 60));
  eo.samples = 0;
  const model::Evaluation e = model::evaluate_model(*use, eo);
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

namespace {
// Each member unposed by its pose: the stored one, or one estimated now (and stored, so the
// next model need not estimate it again). Bodies that are not stored fits are estimated only.
int unpose_members(store::Connection& writer, ModelMembers& members) {
  const store::TemplateRecord t = store::load_template(writer, members.template_id);
  const match::BodyRig& rig = t.require_rig();
  const auto m = members.bodies.rows();
  const auto n = static_cast<Eigen::Index>(rig.vertex_count());
  if (members.bodies.cols() != 3 * n) throw_internal("unpose_members: bodies of another template");
  std::vector<std::optional<match::BodyPose>> poses(static_cast<size_t>(m));
  const bool stored = members.fit_ids.size() == static_cast<size_t>(m);
  if (stored)
    for (Eigen::Index i = 0; i < m; ++i) poses[static_cast<size_t>(i)] = store::load_fit_pose(writer, members.fit_ids[static_cast<size_t>(i)], rig);
  std::vector<char> estimated(static_cast<size_t>(m), 0);
  parallel_for(m, 0, [&](std::int64_t i, int) {
    auto row = members.bodies.row(i);
    mesh::Points body = Eigen::Map<const mesh::Points>(row.data(), n, 3);
    auto& pose = poses[static_cast<size_t>(i)];
    if (!pose) {
      pose = match::estimate_pose(rig, t.rest_positions, t.triangles, body);
      estimated[static_cast<size_t>(i)] = 1;
    }
    const mesh::Points rest = match::unpose(rig, body, *pose, t.rest_positions);
    Eigen::Map<mesh::Points>(row.data(), n, 3) = rest;
  });
  int count = 0;
  for (char e : estimated) count += e;
  if (stored && count > 0) {
    store::Transaction tx(writer);
    for (Eigen::Index i = 0; i < m; ++i)
      if (estimated[static_cast<size_t>(i)]) {
        store::save_fit_pose(writer, members.fit_ids[static_cast<size_t>(i)], rig, *poses[static_cast<size_t>(i)]);
      }
    tx.commit();
  }
  return count;
}
}  // namespace

std::string ModelSpec::pca_description() const {
  if (components) return std::to_string(*components) + " components";
  if (!variance) return "the fewest components whose leave-one-out generalisation error is within 1 mm or 5 % of the lowest";
  return "the fewest components that keep " + fixed(100 * variance.value_or(0.95), 1) + " % of the variance";
}

bool model_exists(const store::Connection& db, const std::string& name) {
  store::Statement st = db.prepare("SELECT 1 FROM models WHERE name = ?");
  st.bind(1, name);
  return st.step();
}

BuiltModel build_model(store::Connection& writer, const ModelSpec& spec, ModelMembers members) {
  const SteadyTime t0 = now();
  BuiltModel out;
  const bool exists = model_exists(writer, spec.name);
  if (exists && spec.if_exists == ModelSpec::IfExists::keep) return out;
  if (exists && spec.if_exists == ModelSpec::IfExists::fail)
    throw_usage("a model named '" + spec.name + "' exists (replace it, or drop it first)");
  if (members.features.rows() != members.bodies.rows() ||
      members.features.cols() != static_cast<Eigen::Index>(spec.features.size()))
    throw_internal("build_model: the features do not match the members or the spec");
  if (spec.pose == ModelSpec::Pose::unposed) out.poses_estimated = unpose_members(writer, members);
  model::PcaOptions o;
  if (spec.components) o.components = *spec.components;
  if (spec.variance) o.variance_fraction = *spec.variance;
  // With under 4 bodies there is nothing to leave out: the PCA's own rule (and its errors) apply.
  if (!spec.components && !spec.variance && members.bodies.rows() >= 4) {
    out.chosen = choose_components(members.bodies);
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
  out.bodies = members.bodies.rows();
  Eigen::MatrixXd weights;
  m.model = model::build_model_in_place(members.bodies, o, &weights);
  members.bodies = model::BodyMatrix();  // the centred copy is no longer needed
  if (!spec.features.empty()) m.features = model::fit_feature_map(weights, members.features, spec.features);
  {
    store::Transaction tx(writer);
    store::Statement del = writer.prepare("DELETE FROM models WHERE name = ?");
    del.bind(1, spec.name);
    del.run("replacing model '" + spec.name + "'");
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
