#include "app/model_actions.h"

#include <algorithm>

#include "app/export.h"
#include "common/errors.h"
#include "fit/pca_fit.h"

namespace bodyspace::app {
// The records, statements and codecs this use case reads and writes.
using namespace store;
namespace {
fit::PcaModelView view(const model::ShapeModel& m) { return {&m.mean, &m.components, &m.variances}; }

const model::FeatureMap& feature_map(const StoredModel& m) {
  if (!m.features) throw_usage("model '" + m.name + "' has no feature map (build it with --features)");
  return *m.features;
}
}  // namespace

mesh::Mesh model_mesh(const Connection& db, const StoredModel& m, mesh::Points positions) {
  return template_mesh(load_template(db, m.template_id), std::move(positions));
}

mesh::Mesh person_with_features(const Connection& db, const StoredModel& m,
                                const std::map<std::string, double>& features) {
  const model::FeatureMap& f = feature_map(m);
  for (const auto& [name, value] : features)
    if (std::find(f.names.begin(), f.names.end(), name) == f.names.end())
      throw_usage("model '" + m.name + "' has no feature '" + name + "'");
  Eigen::VectorXd x(static_cast<Eigen::Index>(f.names.size()));
  for (size_t i = 0; i < f.names.size(); ++i) {
    const auto it = features.find(f.names[i]);
    if (it == features.end())
      throw_usage("give a value for the feature '" + f.names[i] + "' of model '" + m.name + "'");
    x(static_cast<Eigen::Index>(i)) = model::feature_value(it->first, it->second);
  }
  return model_mesh(db, m, m.model.body(model::weights_for(f, x)));
}

EditedBody edit_subject(const Connection& db, const StoredModel& m, const std::string& subject,
                        const std::map<std::string, double>& changes) {
  const model::FeatureMap& f = feature_map(m);
  CodecCache codecs(db);
  EditedBody out;
  out.before = subject_body(db, codecs, subject);
  Eigen::VectorXd df = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(f.names.size()));
  for (const auto& [feature, change] : changes) {
    const auto it = std::find(f.names.begin(), f.names.end(), feature);
    if (it == f.names.end()) throw_usage("model '" + m.name + "' has no feature '" + feature + "'");
    // The feature's current value, to turn a change in kilograms into one of cube roots.
    Statement st = db.prepare("SELECT " + feature_sql(db, model::feature_column(feature), "s") +
                              " FROM subjects s WHERE s.external_id = ?");
    st.bind(1, subject);
    if (!st.step() || st.is_null(0)) throw_usage("subject '" + subject + "' has no value for '" + feature + "'");
    const double now = st.real(0);
    df(it - f.names.begin()) = model::feature_value(feature, now + change) - model::feature_value(feature, now);
  }
  const Eigen::VectorXd dp = model::delta_weights(f, df);
  out.after = out.before;
  out.after.positions += model::as_body(m.model.components.leftCols(dp.size()) * dp);
  return out;
}

mesh::Mesh fit_model_to_markers(const Connection& db, const StoredModel& m, const std::vector<scan::Marker>& markers,
                                double marker_sigma_m, double* rms_m) {
  fit::PcaFitResult r = fit_markers_result(db, m, markers, marker_sigma_m);
  if (rms_m) *rms_m = r.rms_m;
  return model_mesh(db, m, std::move(r.positions));
}

namespace {
// Markers as the PCA fits take them: template vertices (by landmark name) and positions.
struct MarkerTargets {
  std::vector<int> ids;
  std::vector<Eigen::Vector3d> positions;
  fit::PcaFitOptions options;
};
/// \throw Error(input) listing the markers the template's landmarks do not know.
MarkerTargets marker_targets(const TemplateRecord& t, const std::vector<scan::Marker>& markers, double marker_sigma_m) {
  MarkerTargets out;
  out.options.marker_sigma_m = marker_sigma_m;
  std::map<std::string, int> vertex;
  for (const auto& l : t.landmarks) vertex[l.name] = l.vertex;
  std::string unknown;
  for (const auto& mk : markers) {
    const auto it = vertex.find(mk.name);
    if (it == vertex.end())
      unknown += (unknown.empty() ? "" : ", ") + mk.name;
    else
      out.ids.push_back(it->second), out.positions.push_back(mk.position);
  }
  if (!unknown.empty()) throw_input("markers the template '" + t.name + "' does not know: " + unknown);
  return out;
}
}  // namespace

fit::PcaFitResult fit_markers_result(const Connection& db, const StoredModel& m,
                                     const std::vector<scan::Marker>& markers, double marker_sigma_m) {
  const MarkerTargets mt = marker_targets(load_template(db, m.template_id), markers, marker_sigma_m);
  return fit::fit_markers_pca(view(m.model), mt.ids, mt.positions, mt.options);
}

fit::MarkerlessResult fit_scan_markers_result(const Connection& db, const StoredModel& m, const mesh::Mesh& scan,
                                              const std::vector<scan::Marker>& markers, double marker_sigma_m,
                                              const std::function<bool()>& cancelled) {
  const TemplateRecord t = load_template(db, m.template_id);
  MarkerTargets mt = marker_targets(t, markers, marker_sigma_m);
  mt.options.cancelled = cancelled;
  return fit::fit_scan_from_markers(view(m.model), t.triangles, t.poor_region, scan, mt.ids, mt.positions, mt.options);
}

mesh::Mesh fit_model_to_scan(const Connection& db, const StoredModel& m, const mesh::Mesh& scan, bool refine,
                             double* search_rms_m) {
  fit::MarkerlessResult r = fit_scan_result(db, m, scan, refine);
  if (search_rms_m) *search_rms_m = r.search.rms_m;
  return model_mesh(db, m, std::move(r.positions));
}

fit::MarkerlessResult fit_scan_result(const Connection& db, const StoredModel& m, const mesh::Mesh& scan, bool refine,
                                      const std::function<bool()>& cancelled) {
  const TemplateRecord t = load_template(db, m.template_id);
  fit::PcaFitOptions options;
  options.cancelled = cancelled;
  return fit::fit_markerless(view(m.model), t.triangles, t.poor_region, scan, refine, options);
}

}  // namespace bodyspace::app
