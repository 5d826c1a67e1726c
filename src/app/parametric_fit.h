// The template fit with MakeHuman's shape space as its first stage (issue 35): the person is
// fitted in the space of their sex (app/makehuman_space.h: shape, 21 joints and placement,
// to the scan and its markers, match::match_scan), then the non-rigid registration runs from
// that body with the scan's markers (match::refine: as the prior of a stored model runs).
// What the scan does not say is then the space's person, not the template stretched.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "app/makehuman_space.h"
#include "fit/fit_summary.h"
#include "fit/registration.h"
#include "mesh/mesh.h"
#include "scan/markers.h"

namespace bodyspace::app {

struct ParametricFit {
  fit::FitSummary registration;   ///< the registration from the space's body: the fit
  mesh::Points start;             ///< the space's body: the first stage's result
  char sex = 'F';                 ///< the space it was fitted in
  double start_scan_distance_m = 0;  ///< the first stage's mean distance to the scan
  double seconds = 0;             ///< both stages, the space's loading included
};

/// What the first stage prepares once, for fitting many scans (an import's rows, from several
/// threads at once): the rig, and the spaces of the sexes asked for, loaded from the cache.
class MakeHumanPrior {
 public:
  /// `sexes`: "F", "M" or "FM". `tmpl` is copied. \throw Error(usage) for another topology or sex.
  MakeHumanPrior(body::MakeHuman& model, const fit::RegistrationTemplate& tmpl, const std::string& sexes,
                 const MakeHumanSpaceOptions& space = {});
  ~MakeHumanPrior();
  /// The fit of one scan: `sex` one of those prepared, or 0 (each prepared tried, the nearer
  /// kept). Safe to call from several threads at once. \throw as fit_with_makehuman_space.
  ParametricFit fit(const fit::FitOptions& options, const mesh::Mesh& scan, const std::vector<scan::Marker>& markers, char sex,
                    const fit::FitControl& control = {}) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// `tmpl` must be in the MakeHuman template's topology (its rig is MakeHuman's); `sex` 'F',
/// 'M', or 0: both spaces tried, the one whose body lies nearer the scan kept.
/// \throw Error(usage) for another topology or sex, Error(input) as fit::Registration::fit
///        (fewer than 3 markers, unknown names) and match::match_scan (no body-sized piece),
///        Error(cancelled) when `control` cancels.
ParametricFit fit_with_makehuman_space(body::MakeHuman& model, const fit::RegistrationTemplate& tmpl, const fit::FitOptions& options,
                                       const mesh::Mesh& scan, const std::vector<scan::Marker>& markers, char sex,
                                       const fit::FitControl& control = {}, const MakeHumanSpaceOptions& space = {});

}  // namespace bodyspace::app
