#include "app/parametric_fit.h"

#include <optional>
#include <string>

#include "common/errors.h"
#include "common/stopwatch.h"
#include "fit/registration_cache.h"
#include "match/body_rig.h"
#include "match/refine.h"
#include "match/scan_search.h"
#include "transfer/joint_regressor.h"

namespace bodyspace::app {

namespace {
void require_sex(char sex, const std::string& allowed) {
  if (sex != 0 && allowed.find(sex) == std::string::npos)
    throw_usage(std::string("the sex is ") + (allowed == "FM" ? "F or M" : allowed) + ", not '" + std::string(1, sex) + "'");
}

void require_makehuman_topology(body::MakeHuman& model, const fit::RegistrationTemplate& tmpl) {
  const int n = model.body_template().vertex_count();
  if (tmpl.positions.rows() != n)
    throw_usage("MakeHuman's shape space is in the MakeHuman template's topology (" + std::to_string(n) + " vertices); this template has " +
                std::to_string(tmpl.positions.rows()));
}

// The scan's checks and the markers that place the person, before any space is built or
// searched (a space's building takes seconds on a first run).
match::MarkerTargets checked_targets(const fit::RegistrationTemplate& tmpl, const fit::FitOptions& options, const mesh::Mesh& scan,
                                     const std::vector<scan::Marker>& markers) {
  if (!options.use_markers) throw_usage("the fit in MakeHuman's shape space places the person by the scan's markers: fit with markers");
  fit::ScanTarget::require_fittable(scan);
  fit::ScanTarget::require_in_metres(scan);
  match::MarkerTargets targets;
  for (const scan::ResolvedMarker& m : scan::resolve_markers(tmpl.landmarks, markers, tmpl.name.empty() ? "the template" : tmpl.name))
    targets.vertices.push_back(m.vertex), targets.positions.push_back(m.position);
  if (targets.vertices.size() < 3)
    throw_input("at least 3 markers are needed to place the person, got " + std::to_string(targets.vertices.size()));
  scan::require_markers_on_scan(scan.positions, markers);
  return targets;
}
}  // namespace

struct MakeHumanPrior::Impl {
  fit::RegistrationTemplate tmpl;
  body::BodyRig rig;
  std::string sexes;
  std::vector<body::ShapeModel> spaces;  // one a sex, in sexes' order
};

MakeHumanPrior::MakeHumanPrior(body::MakeHuman& model, const fit::RegistrationTemplate& tmpl, const std::string& sexes,
                               const MakeHumanSpaceOptions& space) {
  const int n = model.body_template().vertex_count();
  require_makehuman_topology(model, tmpl);
  if (sexes != "F" && sexes != "M" && sexes != "FM") throw_usage("the spaces are F, M or FM, not '" + sexes + "'");
  impl_ = std::make_unique<Impl>(Impl{tmpl, match::make_rig(model.skeleton(), model.skin_weights(), transfer::default_joint_regressor(), n),
                                      sexes, {}});
  for (char s : sexes) impl_->spaces.push_back(makehuman_space(model, s, space));
}

MakeHumanPrior::~MakeHumanPrior() = default;

ParametricFit MakeHumanPrior::fit(const fit::FitOptions& options, const mesh::Mesh& scan, const std::vector<scan::Marker>& markers, char sex,
                                  const fit::FitControl& control) const {
  const SteadyTime t0 = now();
  const fit::RegistrationTemplate& tmpl = impl_->tmpl;
  require_sex(sex, impl_->sexes);
  const match::MarkerTargets targets = checked_targets(tmpl, options, scan, markers);

  const fit::ScanTarget target(scan);
  fit::RegistrationCache::Lease registration = fit::RegistrationCache::process().acquire(tmpl, match::refinement_options(options, true));
  match::MatchOptions mo;
  mo.region_factor = registration->poor_region_factors();
  mo.cancelled = control.cancelled;
  ParametricFit out;
  std::optional<match::BodyMatch> best;
  for (std::size_t i = 0; i < impl_->sexes.size(); ++i) {
    const char s = impl_->sexes[i];
    if (sex && s != sex) continue;
    const body::ShapeModel& m = impl_->spaces[i];
    const match::ArticulatedBody body(match::ShapeSpace{&m.mean, &m.components, &m.variances}, impl_->rig);
    match::BodyMatch found = match::match_scan(body, tmpl.triangles, scan, target, targets, mo);
    fit::throw_if_cancelled(found.termination);
    if (!best || found.scan_distance_m < best->scan_distance_m) best = std::move(found), out.sex = s;
  }
  out.start = best->positions;
  out.start_scan_distance_m = best->scan_distance_m;
  if (control.on_progress) control.on_progress(std::string("MakeHuman's space (") + (out.sex == 'F' ? "women" : "men") + ") fitted");
  out.registration = match::refine(*registration, out.start, scan, target, markers, control);
  fit::throw_if_cancelled(out.registration.termination);
  out.seconds = seconds_since(t0);
  return out;
}

ParametricFit fit_with_makehuman_space(body::MakeHuman& model, const fit::RegistrationTemplate& tmpl, const fit::FitOptions& options,
                                       const mesh::Mesh& scan, const std::vector<scan::Marker>& markers, char sex,
                                       const fit::FitControl& control, const MakeHumanSpaceOptions& space) {
  const SteadyTime t0 = now();
  require_sex(sex, "FM");
  require_makehuman_topology(model, tmpl);
  checked_targets(tmpl, options, scan, markers);
  const MakeHumanPrior prior(model, tmpl, sex ? std::string(1, sex) : std::string("FM"), space);
  ParametricFit out = prior.fit(options, scan, markers, sex, control);
  out.seconds = seconds_since(t0);  // the space's loading included
  return out;
}

}  // namespace bodyspace::app
