// What the CLI and the query engine do with a stored model, on records of the database: the
// average person with given features, a subject edited by delta-features, fits to markers or
// to a scan. Part of the application layer.
#pragma once
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "fit/pca_fit.h"
#include "mesh/mesh.h"
#include "scan/markers.h"
#include "store/models.h"

namespace bodyspace::app {

/// The model's template as a mesh around these positions (triangles, UVs).
mesh::Mesh model_mesh(const store::Connection& db, const store::StoredModel& m, mesh::Points positions);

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

/// Markers by landmark name onto the model (pose + weights under the prior).
/// \throw Error(input) listing the markers the template's landmarks do not know.
mesh::Mesh fit_model_to_markers(const store::Connection& db, const store::StoredModel& m,
                                const std::vector<scan::Marker>& markers, double marker_sigma_m,
                                double* rms_m = nullptr);

/// The same, with the fit's weights and pose.
fit::PcaFitResult fit_markers_result(const store::Connection& db, const store::StoredModel& m,
                                     const std::vector<scan::Marker>& markers, double marker_sigma_m);

/// A scan with no markers: the PCA search, then (with `refine`) the non-rigid fit from it.
mesh::Mesh fit_model_to_scan(const store::Connection& db, const store::StoredModel& m, const mesh::Mesh& scan,
                             bool refine, double* search_rms_m = nullptr);
/// The same, with the search's weights and pose.
/// `cancelled` (may be empty) is polled while it runs: true stops it with Error(usage).
fit::MarkerlessResult fit_scan_result(const store::Connection& db, const store::StoredModel& m, const mesh::Mesh& scan,
                                      bool refine, const std::function<bool()>& cancelled = {});
/// A scan with markers, the model as the prior (fit::fit_scan_from_markers): `search` is the
/// marker-only fit. \throw Error(input) listing markers the template's landmarks do not know.
fit::MarkerlessResult fit_scan_markers_result(const store::Connection& db, const store::StoredModel& m,
                                              const mesh::Mesh& scan, const std::vector<scan::Marker>& markers,
                                              double marker_sigma_m, const std::function<bool()>& cancelled = {});

}  // namespace bodyspace::app
