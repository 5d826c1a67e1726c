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

ParametricFit fit_with_makehuman_space(body::MakeHuman& model, const fit::RegistrationTemplate& tmpl, const fit::FitOptions& options,
                                       const mesh::Mesh& scan, const std::vector<scan::Marker>& markers, char sex,
                                       const fit::FitControl& control, const MakeHumanSpaceOptions& space) {
  const SteadyTime t0 = now();
  const int n = model.body_template().vertex_count();
  if (tmpl.positions.rows() != n)
    throw_usage("MakeHuman's shape space is in the MakeHuman template's topology (" + std::to_string(n) + " vertices); this template has " +
                std::to_string(tmpl.positions.rows()));
  if (sex != 0 && sex != 'F' && sex != 'M') throw_usage(std::string("the sex is F or M, not '") + sex + "'");
  if (!options.use_markers) throw_usage("the fit in MakeHuman's shape space places the person by the scan's markers: fit with markers");
  // The scan's checks before the space is built (seconds on a first run).
  fit::ScanTarget::require_fittable(scan);
  fit::ScanTarget::require_in_metres(scan);
  match::MarkerTargets targets;
  for (const scan::ResolvedMarker& m : scan::resolve_markers(tmpl.landmarks, markers, tmpl.name.empty() ? "the template" : tmpl.name))
    targets.vertices.push_back(m.vertex), targets.positions.push_back(m.position);
  if (targets.vertices.size() < 3)
    throw_input("at least 3 markers are needed to place the person, got " + std::to_string(targets.vertices.size()));

  const body::BodyRig rig = match::make_rig(model.skeleton(), model.skin_weights(), transfer::default_joint_regressor(), n);
  const fit::ScanTarget target(scan);
  fit::RegistrationCache::Lease registration = fit::RegistrationCache::process().acquire(tmpl, match::refinement_options(options, true));
  match::MatchOptions mo;
  mo.region_factor = registration->poor_region_factors();
  mo.cancelled = control.cancelled;
  ParametricFit out;
  std::optional<match::BodyMatch> best;
  for (char s : sex ? std::string(1, sex) : std::string("FM")) {
    const body::ShapeModel m = makehuman_space(model, s, space);
    const match::ArticulatedBody body(match::ShapeSpace{&m.mean, &m.components, &m.variances}, rig);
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

}  // namespace bodyspace::app
