#include "app/model_building.h"

#include <nlohmann/json.hpp>

#include "common/errors.h"
#include "common/stopwatch.h"
#include "common/table.h"
#include "model/features.h"
#include "store/models.h"

namespace bodyspace::app {

std::string ModelSpec::options_json() const {
  nlohmann::json how = nlohmann::json::object();
  if (components) how["components"] = *components;
  if (variance) how["variance"] = *variance;
  how["features"] = features;
  return how.dump();
}

std::string ModelSpec::pca_description() const {
  if (components) return std::to_string(*components) + " components";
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
  model::PcaOptions o;
  if (spec.components) o.components = *spec.components;
  if (spec.variance) o.variance_fraction = *spec.variance;
  store::StoredModel m;
  m.name = spec.name;
  m.selection = spec.selection;
  m.template_id = members.template_id;
  m.members = std::move(members.fit_ids);
  m.options_json = spec.options_json();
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
