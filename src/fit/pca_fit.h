// Fitting in PCA space (Allen et al. 2003, sections 4.4 and 4.5): a body is the model's
// mean plus a weighted sum of its components, placed by a rigid motion; find the pose and
// the weights from markers alone, or from a scan with no markers, under the prior
// Ep = sum (p_i / sigma_i)^2. Components are raised in stages (the first few shape the body
// coarsely, later ones refine it), so early steps cannot chase noise.
//
// The model comes as plain arrays (fit/ sits above model/ in the module order).
#pragma once
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "fit/correspondence.h"
#include "mesh/mesh.h"

namespace bodyspace::fit {

struct PcaModelView {
  const Eigen::VectorXd* mean = nullptr;        ///< 3n
  const Eigen::MatrixXd* components = nullptr;  ///< 3n x k
  const Eigen::VectorXd* variances = nullptr;   ///< k
};

struct PcaFitOptions {
  std::vector<int> stages = {5, 10, 20, 40, 0};  ///< components per stage (0: all)
  int iterations_per_stage = 8;
  double marker_sigma_m = 0.005;   ///< marker noise: weighs the markers against the prior
  double data_sigma_m = 0.003;     ///< scan residual scale, for markerless fitting
  double max_distance_m = 0.10;
  int threads = 0;
  /// Polled between iterations of the search and the refinement; true stops the fit with
  /// Error(usage) "the fit was cancelled" (a query's time limit, say). Empty: never.
  std::function<bool()> cancelled;
};

struct PcaFitResult {
  Eigen::VectorXd weights;                       ///< all k (unused components 0)
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  mesh::Points positions;                        ///< the fitted body, posed, template topology
  double rms_m = 0;                              ///< marker or data residual at the end
};

/// Markers: template vertex ids and where the markers are (metres).
/// \throw Error(usage) with fewer than 3 markers.
PcaFitResult fit_markers_pca(const PcaModelView& model, const std::vector<int>& marker_vertices,
                             const std::vector<Eigen::Vector3d>& marker_positions, const PcaFitOptions& options = {});

/// A scan with no markers; the scan must face the template's way (+Z) and stand upright.
PcaFitResult fit_scan_pca(const PcaModelView& model, const mesh::Triangles& triangles, const mesh::Mesh& scan,
                          const PcaFitOptions& options = {});

struct MarkerlessResult {
  PcaFitResult search;           ///< the PCA-space search alone
  mesh::Points positions;        ///< after the non-rigid refinement (or the search's, without it)
};

/// The markerless path of section 4.4: the PCA search, then its result as the template of
/// the non-rigid registration without the marker term (skipped when `refine` is false).
/// `poor_region`: template vertices that scan poorly (see poor_regions.h).
MarkerlessResult fit_markerless(const PcaModelView& model, const mesh::Triangles& triangles, const std::vector<int>& poor_region,
                                const mesh::Mesh& scan, bool refine = true, const PcaFitOptions& options = {});

/// A scan with markers, fitted with the model as the prior: the model's marker-only fit (the
/// person's shape and pose from the markers), then the non-rigid registration without the
/// marker term from it. The model knows how bodies slide along their surface where markers
/// are sparse, which the template's warp cannot (on MakeHuman scans: 3.4-4.7 mm mean error
/// against 6.8 mm for the registration from the template).
MarkerlessResult fit_scan_from_markers(const PcaModelView& model, const mesh::Triangles& triangles, const std::vector<int>& poor_region,
                                       const mesh::Mesh& scan, const std::vector<int>& marker_vertices,
                                       const std::vector<Eigen::Vector3d>& marker_positions, const PcaFitOptions& options = {});

}  // namespace bodyspace::fit
