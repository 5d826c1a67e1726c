// Matching the articulated body to a scan with no markers (or with markers as well): a
// search that does not depend on a lucky start.
//
// - The start comes from the scan itself: its largest connected piece must be body-sized;
//   its floor, height and horizontal principal axes place the model, and the lateral axis
//   gives four yaw hypotheses (either way along it, and across it), so that a person facing
//   backwards or turned by any angle is found. Each hypothesis is fitted coarsely; the two
//   that fit the scan best in both directions are fitted finely, and the better wins (the fit
//   tells front from back).
// - Correspondences run in both directions (model -> scan and scan -> model), coarse to fine
//   (fewer components and a wide search radius first), trimmed by distance and normals, and
//   under a robust loss; scan points on a hole's rim do not pull, nor do bridged points whose
//   normals disagree with the body's.
#pragma once
#include <functional>
#include <vector>

#include "fit/correspondence.h"
#include "match/articulated_body.h"
#include "match/body_solver.h"
#include "mesh/mesh.h"
#include "scan/markers.h"

namespace bodyspace::match {

/// Where a standing person's scan stands: its largest connected piece's floor, height,
/// horizontal centre and lateral (widest horizontal) axis.
struct ScanFrame {
  double floor_y = 0, height_m = 0;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();   ///< area-weighted, of the piece
  Eigen::Vector3d lateral = Eigen::Vector3d::UnitX();  ///< unit, horizontal
  int piece_vertices = 0;
};

/// \throw Error(input) when the scan has no triangles, or no body-sized piece (0.8 to 2.5 m
/// tall and at least 1,000 vertices; the message gives the largest piece's size).
ScanFrame scan_frame(const mesh::Mesh& scan);

struct MatchOptions {
  int yaw_hypotheses = 4;       ///< 1, 2 or 4 (along the lateral axis, reversed, and across)
  int model_samples = 1500;     ///< body points drawn to the scan per round (area-weighted)
  int scan_samples = 1500;      ///< scan points drawn to the body per round
  /// How much more densely the hands are sampled than their area says. A hand's turn is told
  /// by its shape, it is 3 % of the body's area (some 40 samples at 1), and the hands hold most
  /// of the template's vertices, so a hand turned a few degrees wrong dominated the failures
  /// (measured: 17-27 mm on the hands of every failed markerless fit).
  double hand_sample_boost = 4;
  double data_sigma_m = 0.01;   ///< scale of a surface residual
  double marker_sigma_m = scan::kMarkerSigmaMetres;
  /// Per template vertex, the poor regions' factors (fit::Registration::poor_region_factors; empty:
  /// none): their pull is weighted by fit::poor_region_weights at kPoorRegionFloorSearch.
  Eigen::VectorXd region_factor;
  int threads = 0;
  std::uint64_t seed = 1;       ///< for the samples (the same seed, the same fit)
  std::function<bool()> cancelled;  ///< polled each round and iteration: true stops the fit

  /// \throw Error(usage) for a sigma that is not between 0.1 mm and 1 m (0, NaN or 1e-300
  ///        made the solver's residuals overflow: Ceres gave up and the fit was kept).
  void validate() const;
};

struct BodyMatch {
  BodyParameters parameters;     ///< with the components of the body it was fitted with
  int shape_components = 0;      ///< the last this many parameters are shape weights
  mesh::Points positions;        ///< the fitted body, template topology
  double scan_distance_m = 0;    ///< mean distance of the body's points to the scan (those within 3 cm)
  double yaw_deg = 0;            ///< the chosen hypothesis' start yaw
  std::vector<double> hypothesis_scores;  ///< per hypothesis (lower is better)
  double seconds = 0;
  /// converged, or cancelled (the parameters then are where the fit had got to).
  fit::Termination termination = fit::Termination::converged;

  /// The largest joint rotation of the fit, in degrees.
  double pose_max_deg() const;
};

/// The body's markers, for a fit with markers (vertex, position); may be empty.
struct MarkerTargets {
  std::vector<int> vertices;
  std::vector<Eigen::Vector3d> positions;
};

/// Fits the body to the scan (markers, when given, join the scan terms and give the start).
/// `target` is the scan prepared for closest points (metres), which the registration after the
/// search reuses. \throw Error(input) as scan_frame.
BodyMatch match_scan(const ArticulatedBody& body, const mesh::Triangles& triangles, const mesh::Mesh& scan,
                     const fit::ScanTarget& target, const MarkerTargets& markers, const MatchOptions& options);

/// Fits the body to markers alone: placement from the markers, then pose and shape under the
/// prior, robust to markers put in the wrong place.
/// \throw Error(usage) with fewer than 3 markers.
BodyMatch match_markers(const ArticulatedBody& body, const MarkerTargets& markers, const MatchOptions& options);

}  // namespace bodyspace::match
