// What the CLI and the query engine do with a stored model, on records of the database: the
// average person with given features, a subject edited by delta-features, fits to markers or
// to a scan. Part of the application layer.
#pragma once
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "body/landmarks.h"
#include "match/scan_search.h"
#include "mesh/mesh.h"
#include "scan/markers.h"
#include "store/models.h"

namespace bodyspace::app {

/// The model's template as a mesh around these positions (triangles, UVs).
mesh::Mesh model_mesh(const store::Connection& db, const store::StoredModel& m, mesh::Points positions);

/// Whether the model's components describe unposed bodies (models.options "pose").
bool model_is_unposed(const store::StoredModel& m);

/// A body's weights in the model (all its components, in units of the model, not sigmas). For
/// an unposed model the body is unposed first, by its pose estimated against the template
/// (as the model's members were), so that a stance does not pass for a shape.
/// \throw Error(usage) for a body of another template.
Eigen::VectorXd model_weights(const store::TemplateRecord& t, const store::StoredModel& m, const mesh::Points& body);

/// A body moved along the model's components by `dp` (units of the model, the first dp.size()
/// components) and its weights after the move. For an unposed model the move happens in the
/// rest pose: the body is unposed by its pose estimated against the template, moved, and
/// reposed, so that a taller person's bent knee stays bent (adding a rest-pose delta to a posed
/// body would lengthen the shin along the rest pose's direction).
/// \throw Error(usage) for a body of another template.
struct ModelMove {
  mesh::Points positions;
  Eigen::VectorXd weights;  ///< of the moved body, all components
};
ModelMove move_along_model(const store::TemplateRecord& t, const store::StoredModel& m, const mesh::Points& body,
                           const Eigen::VectorXd& dp);

/// The average person with these features (every feature of the model's map must be given;
/// "weight" in kilograms, "height" in metres, "age" in years, others as stored).
/// \throw Error(usage) naming a missing or unknown feature, or a model without a feature map.
mesh::Mesh person_with_features(const store::Connection& db, const store::StoredModel& m,
                                const std::map<std::string, double>& features);

/// The subject's latest fit (`before`) moved by delta p = M delta f (`after`), for feature
/// changes in the subjects' units (height +0.05 m, weight +10 kg). \throw Error(usage) as above.
struct EditedBody {
  mesh::Mesh before, after;
};
EditedBody edit_subject(const store::Connection& db, const store::StoredModel& m, const std::string& subject,
                        const std::map<std::string, double>& changes);

/// How markers name the template's vertices: the template's own landmarks, or a user's set
/// (a scanning lab's names: `name,vertex[,description]` CSV, or a set stored in the database).
struct MarkerNames {
  const std::vector<body::Landmark>* landmarks = nullptr;  ///< null: the template's
};

/// The landmarks a command's markers are named by: a user's file (`name,vertex[,description]`
/// CSV, vertices of the model's template) or a set stored in the database by that name, when
/// given; else the template's own.
class LandmarkChoice {
 public:
  /// \throw Error(input) naming the file and line of a malformed landmark file, or a name that
  /// is neither a file nor a stored set (the sets are listed).
  /// `file` is where a file of that name would be (the query language resolves names against its
  /// base folder); empty: `file_or_set` itself.
  LandmarkChoice(const store::Connection& db, const store::StoredModel& m, const std::string& file_or_set,
                 const std::filesystem::path& file = {});
  MarkerNames names() const { return {landmarks_ ? &*landmarks_ : nullptr}; }

 private:
  std::optional<std::vector<body::Landmark>> landmarks_;
};

/// What a fit with the model gives: the articulated fit (pose, shape weights, placement) and,
/// after the non-rigid refinement, the final body.
struct ModelFit {
  match::BodyMatch match;
  mesh::Points positions;     ///< the refined body (or the articulated fit's, without refinement)
  bool refined = false;
  double marker_rms_m = 0;    ///< the articulated fit's residual at the markers (0 without markers)
  Eigen::VectorXd weights;    ///< the model's shape weights (all of its components)
  /// `positions` as a mesh of the model's template (triangles, UVs), from the template the fit
  /// loaded: what a caller writes (the calls below that take a database fill it; the
  /// import's fit_scan_with_model leaves it empty).
  mesh::Mesh mesh;
};

/// Markers onto the model: pose, shape and placement under the prior, robust to markers on
/// the wrong place. \throw Error(input) listing the markers the landmarks do not know;
/// Error(usage) for a model whose template has no rig.
ModelFit fit_markers_result(const store::Connection& db, const store::StoredModel& m, const std::vector<scan::Marker>& markers,
                            double marker_sigma_m, const MarkerNames& names = {}, const std::function<bool()>& cancelled = {});

/// A scan fitted with the model, with or without markers (empty: the markerless search; else
/// the model as the prior), on the model's template record `t` (no database needed: what the
/// import's workers call). `refine`: go on to the non-rigid fit.
/// \throw Error(usage) for a model of another template; as the two below otherwise.
ModelFit fit_scan_with_model(const store::TemplateRecord& t, const store::StoredModel& m, const mesh::Mesh& scan,
                             const std::vector<scan::Marker>& markers, double marker_sigma_m, const MarkerNames& names, bool refine,
                             const std::function<bool()>& cancelled = {});

/// A scan with no markers: the search (any yaw, any standing pose), then (with `refine`) the
/// non-rigid fit from the posed model body with its landmarks as soft markers.
/// `cancelled` (may be empty) is polled while it runs: true stops it with Error(usage).
/// \throw Error(input) for a scan with no body-sized piece.
ModelFit fit_scan_result(const store::Connection& db, const store::StoredModel& m, const mesh::Mesh& scan, bool refine,
                         const std::function<bool()>& cancelled = {});

/// A scan with markers, the model as the prior: the articulated fit to the markers and the scan
/// together, then the non-rigid fit from it with the scan's markers.
/// \throw Error(input) listing markers the landmarks do not know.
ModelFit fit_scan_markers_result(const store::Connection& db, const store::StoredModel& m, const mesh::Mesh& scan,
                                 const std::vector<scan::Marker>& markers, double marker_sigma_m, const MarkerNames& names = {},
                                 const std::function<bool()>& cancelled = {});

}  // namespace bodyspace::app
