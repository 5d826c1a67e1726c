// Template-based non-rigid registration (Allen, Curless & Popovic 2003, section 3): one
// affine transform per template vertex, minimising alpha*Ed + beta*Es + gamma*Em over a
// schedule of weights at two resolutions, holes filled from the template.
//
// A Registration is built once per template (in the manner of geometry-central's solvers):
// the smoothness and fold edges, the poor regions' factors, the decimated template of the
// low resolution, and the fast solver's pattern and symbolic factorisation at each
// resolution. fit() then runs any number of times; an importer keeps one per worker.
// fit/registration_cache.h keeps them across calls, so that a process prepares a template once.
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "body/landmarks.h"
#include "fit/correspondence.h"
#include "fit/fit_options.h"
#include "fit/fit_summary.h"
#include "mesh/mesh.h"
#include "fit/poor_regions.h"
#include "scan/markers.h"

namespace bodyspace::fit {

/// The template a registration deforms.
struct RegistrationTemplate {
  mesh::Points positions;  ///< metres, at rest
  mesh::Triangles triangles;
  std::vector<body::Landmark> landmarks;  ///< where markers sit (may be empty for fits without markers)
  std::vector<int> poor_region;           ///< template vertices that scan poorly (see poor_regions.h)
  std::string name = "the template";      ///< how errors name it (markers it does not know)
};

/// What a caller can do while a fit runs.
struct FitControl {
  std::function<void(const std::string&)> on_progress;  ///< a line per stage
  /// Polled between iterations; true stops the fit: the summary then says
  /// Termination::cancelled and holds the positions reached so far.
  std::function<bool()> cancelled;
};

/// The template's poor-region factors (region_factors at the options' taper) that a
/// Registration of it weighs its data by: what a caller needs before the registration is
/// prepared (the articulated search, while the registration is prepared beside it).
Eigen::VectorXd template_region_factors(const RegistrationTemplate& tmpl, const FitOptions& options);

/// One fit of a prepared template: the scan, its markers, and where to start from.
struct FitRequest {
  const mesh::Mesh* scan = nullptr;  ///< metres; per-vertex confidence used when present
  /// The scan prepared for closest points, in metres (what a caller that fits the scan more
  /// than once, as the model-based fits do, builds once); null: built here.
  const ScanTarget* target = nullptr;
  const std::vector<scan::Marker>* markers = nullptr;  ///< null: none
  /// Template topology, metres: the body the transforms act on (a model body already on the
  /// scan); null: the template itself. The template's own preparation serves either way.
  const mesh::Points* start = nullptr;
  double poor_region_floor = kPoorRegionFloorWithMarkers;  ///< see poor_region_weights
};

class Registration {
 public:
  /// \throw Error(usage) for bad options (FitOptions::validate), Error(input) for a template
  ///        that looks like millimetres or has no triangles.
  Registration(RegistrationTemplate tmpl, const FitOptions& options);
  ~Registration();
  Registration(Registration&&) noexcept;
  Registration& operator=(Registration&&) noexcept;

  /// Fits the template to the scan (metres; per-vertex confidence used when present).
  /// Not safe to call from two threads at once on one object (the solvers keep their factors):
  /// use one Registration per worker.
  /// \throw Error(input) for a scan without triangles, one that looks like millimetres, markers
  ///        whose names the landmarks lack (all listed), fewer than 3 markers when markers are used.
  FitSummary fit(const mesh::Mesh& scan, const std::vector<scan::Marker>& markers, const FitControl& control = {});
  /// The same from a request. \throw as above, and Error(internal) for a target of another scan.
  FitSummary fit(const FitRequest& request, const FitControl& control = {});

  const FitOptions& options() const;
  const RegistrationTemplate& registration_template() const;
  double preparation_seconds() const;  ///< the one-time work in the constructor
  /// Per template vertex, the poor regions' factors (region_factors): what the articulated
  /// body's search weighs its data by too (poor_region_weights).
  const Eigen::VectorXd& poor_region_factors() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bodyspace::fit
