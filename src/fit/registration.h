// Template-based non-rigid registration (Allen, Curless & Popovic 2003, section 3): one
// affine transform per template vertex, minimising alpha*Ed + beta*Es + gamma*Em over a
// schedule of weights at two resolutions, holes filled from the template.
//
// A Registration is built once per template (in the manner of geometry-central's solvers):
// the smoothness and fold edges, the poor regions' factors, the decimated template of the
// low resolution, and the fast solver's pattern and symbolic factorisation at each
// resolution. fit() then runs any number of times; an importer keeps one per worker. The
// one-shot fit_template() builds one and fits once.
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "body/landmarks.h"
#include "fit/fit_options.h"
#include "fit/fit_summary.h"
#include "mesh/mesh.h"
#include "scan/markers.h"

namespace bodyspace::fit {

/// The template a registration deforms.
struct RegistrationTemplate {
  mesh::Points positions;  ///< metres, at rest
  mesh::Triangles triangles;
  std::vector<body::Landmark> landmarks;  ///< where markers sit (may be empty for fits without markers)
  std::vector<int> poor_region;           ///< template vertices that scan poorly (see poor_regions.h)
};

/// What a caller can do while a fit runs.
struct FitControl {
  std::function<void(const std::string&)> on_progress;  ///< a line per stage
  /// Polled between iterations; true stops the fit: the summary then says
  /// Termination::cancelled and holds the positions reached so far.
  std::function<bool()> cancelled;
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

  const FitOptions& options() const;
  const RegistrationTemplate& registration_template() const;
  double preparation_seconds() const;  ///< the one-time work in the constructor

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The template's arrays, for the one-shot fit.
struct FitInput {
  const mesh::Points* template_positions = nullptr;  ///< metres
  const mesh::Triangles* template_triangles = nullptr;
  const std::vector<body::Landmark>* landmarks = nullptr;
  const mesh::Mesh* scan = nullptr;  ///< metres; confidence used when present
  const std::vector<scan::Marker>* markers = nullptr;
  std::vector<int> poor_region;  ///< template vertices that scan poorly
};

/// Builds a Registration for the input's template and fits once (what a single fit needs).
/// \throw as Registration's constructor and fit().
FitSummary fit_template(const FitInput& input, const FitOptions& options, const FitControl& control = {});

}  // namespace bodyspace::fit
