#include "app/model_actions.h"

#include <algorithm>
#include <cmath>
#include <future>
#include <optional>

#include "app/export.h"
#include "app/measured_features.h"
#include "app/model_building.h"
#include "common/errors.h"
#include "common/file_util.h"
#include <filesystem>

#include "fit/registration_cache.h"
#include "match/body_pose.h"
#include "match/refine.h"
#include "store/landmark_sets.h"

namespace bodyspace::app {
// The records, statements and codecs this use case reads and writes.
using namespace store;
namespace {
const body::FeatureMap& feature_map(const StoredModel& m) {
  if (!m.features) throw_usage("model '" + m.name + "' has no feature map (build it with --features)");
  return *m.features;
}

// The body unposed by its pose estimated against the template (as an unposed model's members
// were); `pose` is set to that pose, which reposes the result onto the body.
mesh::Points unposed_against_template(const TemplateRecord& t, const mesh::Points& body, body::BodyPose& pose) {
  const body::BodyRig& rig = t.require_rig();
  pose = match::estimate_pose(rig, t.rest_positions, t.triangles, body);
  return match::unpose(rig, body, pose, t.rest_positions);
}
}  // namespace

bool model_is_unposed(const StoredModel& m) { return options_unposed(m.options_json); }

Eigen::VectorXd model_weights(const TemplateRecord& t, const StoredModel& m, const mesh::Points& body) {
  if (body.rows() != m.model.vertex_count() || t.id != m.template_id)
    throw_usage("the body is not of model '" + m.name + "''s template");
  if (!model_is_unposed(m)) return m.model.project(body);
  body::BodyPose pose;
  return m.model.project(unposed_against_template(t, body, pose));
}

ModelMove move_along_model(const TemplateRecord& t, const StoredModel& m, const mesh::Points& body, const Eigen::VectorXd& dp) {
  if (body.rows() != m.model.vertex_count() || t.id != m.template_id)
    throw_usage("the body is not of model '" + m.name + "''s template");
  const mesh::Points delta = body::as_body(m.model.components.leftCols(dp.size()) * dp);
  ModelMove out;
  if (!model_is_unposed(m)) {
    out.positions = body + delta;
    out.weights = m.model.project(out.positions);
    return out;
  }
  body::BodyPose pose;
  const mesh::Points rest = unposed_against_template(t, body, pose) + delta;
  out.weights = m.model.project(rest);
  out.positions = match::repose(t.require_rig(), rest, pose);
  return out;
}

mesh::Mesh model_mesh(const Connection& db, const StoredModel& m, mesh::Points positions) {
  return template_mesh(load_template(db, m.template_id), std::move(positions));
}

mesh::Mesh person_with_features(const Connection& db, const StoredModel& m,
                                const std::map<std::string, double>& features) {
  const body::FeatureMap& f = feature_map(m);
  for (const auto& [name, value] : features)
    if (std::find(f.names.begin(), f.names.end(), name) == f.names.end())
      throw_usage("model '" + m.name + "' has no feature '" + name + "'");
  Eigen::VectorXd x(static_cast<Eigen::Index>(f.names.size()));
  for (size_t i = 0; i < f.names.size(); ++i) {
    const auto it = features.find(f.names[i]);
    if (it == features.end())
      throw_usage("give a value for the feature '" + f.names[i] + "' of model '" + m.name + "'");
    x(static_cast<Eigen::Index>(i)) = body::feature_value(it->first, it->second);
  }
  Eigen::VectorXd w = model::weights_for(f, x);
  const auto which = measured_features(f);
  const store::TemplateRecord t = load_template(db, m.template_id);
  if (!which.empty() && t.rest_positions.rows() == transfer::default_joint_regressor().vertex_count) {
    // Measurements requested: the body is measured again until it has them (measured_features.h).
    const anthropometry::Measurer measurer = anthropometry::makehuman_measurer(t.triangles, t.landmarks);
    w = made_to_measure(db, m, measurer, which, x, "the features").weights;
  }
  return template_mesh(t, m.model.body(w));
}

EditedBody edit_subject(const Connection& db, const StoredModel& m, const std::string& subject,
                        const std::map<std::string, double>& changes) {
  const body::FeatureMap& f = feature_map(m);
  CodecCache codecs(db);
  EditedBody out;
  out.before = subject_body(db, codecs, subject);
  Eigen::VectorXd df = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(f.names.size()));
  for (const auto& [feature, change] : changes) {
    const auto it = std::find(f.names.begin(), f.names.end(), feature);
    if (it == f.names.end()) throw_usage("model '" + m.name + "' has no feature '" + feature + "'");
    // The feature's current value, to turn a change in kilograms into one of cube roots.
    Statement st = db.prepare("SELECT " + feature_sql(db, body::feature_column(feature), "s") +
                              " FROM subjects s WHERE s.external_id = ?");
    st.bind(1, subject);
    if (!st.step() || st.is_null(0)) throw_usage("subject '" + subject + "' has no value for '" + feature + "'");
    const double now = st.real(0);
    df(it - f.names.begin()) = body::feature_value(feature, now + change) - body::feature_value(feature, now);
  }
  out.after = out.before;
  out.after.positions = move_along_model(codecs.template_record(m.template_id), m, out.before.positions, model::delta_weights(f, df)).positions;
  return out;
}

LandmarkChoice::LandmarkChoice(const Connection& db, const StoredModel& m, const std::string& file_or_set,
                               const std::filesystem::path& file) {
  if (file_or_set.empty()) return;
  const std::filesystem::path path = file.empty() ? std::filesystem::path(file_or_set) : file;
  if (std::filesystem::exists(path)) {
    const TemplateRecord t = load_template(db, m.template_id);
    landmarks_ = body::parse_landmarks(read_file(path), path.string(), static_cast<int>(t.rest_positions.rows()));
    return;
  }
  landmarks_ = load_landmark_set(db, file_or_set);
  if (!landmarks_) {
    std::string sets;
    for (const auto& [name, size] : list_landmark_sets(db)) sets += (sets.empty() ? "" : ", ") + name;
    throw_input("'" + file_or_set + "' is neither a landmark file nor a landmark set of the database (" +
                (sets.empty() ? "it has none: bodyspace db landmarks add DB NAME FILE" : "sets: " + sets) + ")");
  }
}

namespace {
// The model's articulated body: the model's shape space on its template's rig.
struct ModelBody {
  const TemplateRecord& tmpl;
  match::ShapeSpace space;
  std::optional<match::ArticulatedBody> body;
  ModelBody(const TemplateRecord& t, const StoredModel& m) : tmpl(t) {
    space = {&m.model.mean, &m.model.components, &m.model.variances};
    body.emplace(space, tmpl.require_rig());
  }
};

const std::vector<body::Landmark>& landmarks_of(const TemplateRecord& t, const MarkerNames& names) {
  return names.landmarks ? *names.landmarks : t.landmarks;
}
std::string landmarks_name(const TemplateRecord& t, const MarkerNames& names) {
  return names.landmarks ? std::string("the landmark set") : "the template '" + t.name + "'";
}

/// \throw Error(input) listing the markers the landmarks do not know.
match::MarkerTargets marker_targets(const TemplateRecord& t, const std::vector<scan::Marker>& markers, const MarkerNames& names) {
  match::MarkerTargets out;
  for (const scan::ResolvedMarker& m : scan::resolve_markers(landmarks_of(t, names), markers, landmarks_name(t, names)))
    out.vertices.push_back(m.vertex), out.positions.push_back(m.position);
  return out;
}

// What the template's registration is prepared from (fit/registration_cache.h keeps it).
fit::RegistrationTemplate registration_template(const TemplateRecord& t, const MarkerNames& names) {
  return {t.rest_positions, t.triangles, landmarks_of(t, names), t.poor_region, landmarks_name(t, names)};
}

double marker_rms(const mesh::Points& body, const match::MarkerTargets& mt) {
  double ss = 0;
  for (size_t i = 0; i < mt.vertices.size(); ++i) ss += (body.row(mt.vertices[i]).transpose() - mt.positions[i]).squaredNorm();
  return mt.vertices.empty() ? 0 : std::sqrt(ss / static_cast<double>(mt.vertices.size()));
}

ModelFit result_of(const match::ArticulatedBody& body, const StoredModel& m, match::BodyMatch found) {
  ModelFit out;
  out.weights = Eigen::VectorXd::Zero(m.model.component_count());
  out.weights.head(body.layout().components) = found.parameters.x.tail(body.layout().components);
  out.positions = found.positions;
  out.match = std::move(found);
  return out;
}

// The non-rigid fit from the model body, on the template's prepared registration and the
// scan target the search used (match/refine.h).
void refine_fit(fit::Registration& registration, const mesh::Mesh& scan, const fit::ScanTarget& target,
                const std::vector<scan::Marker>& markers, const std::function<bool()>& cancelled, ModelFit& fit) {
  fit::FitControl control;
  control.cancelled = cancelled;
  fit::FitSummary r = match::refine(registration, fit.match.positions, scan, target, markers, control);
  fit::throw_if_cancelled(r.termination);
  fit.positions = std::move(r.positions);
  fit.refined = true;
}

match::MatchOptions match_options(double marker_sigma_m, const std::function<bool()>& cancelled) {
  match::MatchOptions o;
  o.marker_sigma_m = marker_sigma_m;
  o.cancelled = cancelled;
  return o;
}
}  // namespace

ModelFit fit_markers_result(const Connection& db, const StoredModel& m, const std::vector<scan::Marker>& markers, double marker_sigma_m,
                            const MarkerNames& names, const std::function<bool()>& cancelled) {
  const TemplateRecord t = load_template(db, m.template_id);
  const ModelBody mb(t, m);
  const match::MarkerTargets mt = marker_targets(mb.tmpl, markers, names);
  ModelFit out = result_of(*mb.body, m, match::match_markers(*mb.body, mt, match_options(marker_sigma_m, cancelled)));
  fit::throw_if_cancelled(out.match.termination);
  out.marker_rms_m = marker_rms(out.positions, mt);
  out.mesh = template_mesh(t, out.positions);
  return out;
}

ModelFit fit_scan_with_model(const TemplateRecord& t, const StoredModel& m, const mesh::Mesh& scan, const std::vector<scan::Marker>& markers,
                             double marker_sigma_m, const MarkerNames& names, bool refine, const std::function<bool()>& cancelled) {
  if (t.id != m.template_id)
    throw_usage("model '" + m.name + "' is of another template (template " + std::to_string(m.template_id) + ", not '" + t.name + "')");
  fit::ScanTarget::require_fittable(scan);
  const ModelBody mb(t, m);
  const match::MarkerTargets mt = markers.empty() ? match::MarkerTargets{} : marker_targets(mb.tmpl, markers, names);
  scan::require_markers_on_scan(scan.positions, markers);  // after the names: the more telling error
  // One target for the scan, which the search and the registration after it both query; the
  // template's registration, whose region factors the search weighs its data by too.
  const fit::ScanTarget target(scan);
  // The registration the refinement needs is prepared (the first time in a process) on the
  // other core while the search runs.
  const fit::RegistrationTemplate rt = registration_template(t, names);
  const fit::FitOptions refining = match::refinement_options({}, !markers.empty());
  std::future<fit::RegistrationCache::Lease> registration;
  if (refine)
    registration = std::async(std::launch::async, [&rt, &refining] { return fit::RegistrationCache::process().acquire(rt, refining); });
  match::MatchOptions o = match_options(marker_sigma_m, cancelled);
  o.region_factor = fit::template_region_factors(rt, refining);
  ModelFit out = result_of(*mb.body, m, match::match_scan(*mb.body, mb.tmpl.triangles, scan, target, mt, o));
  fit::throw_if_cancelled(out.match.termination);
  out.marker_rms_m = marker_rms(out.match.positions, mt);
  if (refine) refine_fit(*registration.get(), scan, target, markers, cancelled, out);
  return out;
}

ModelFit fit_scan_result(const Connection& db, const StoredModel& m, const mesh::Mesh& scan, bool refine,
                         const std::function<bool()>& cancelled) {
  const TemplateRecord t = load_template(db, m.template_id);
  ModelFit out = fit_scan_with_model(t, m, scan, {}, scan::kMarkerSigmaMetres, {}, refine, cancelled);
  out.mesh = template_mesh(t, out.positions);
  return out;
}

ModelFit fit_scan_markers_result(const Connection& db, const StoredModel& m, const mesh::Mesh& scan, const std::vector<scan::Marker>& markers,
                                 double marker_sigma_m, const MarkerNames& names, const std::function<bool()>& cancelled) {
  const TemplateRecord t = load_template(db, m.template_id);
  ModelFit out = fit_scan_with_model(t, m, scan, markers, marker_sigma_m, names, true, cancelled);
  out.mesh = template_mesh(t, out.positions);
  return out;
}

}  // namespace bodyspace::app
