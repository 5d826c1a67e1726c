// The non-rigid registration from a fitted model body (Allen et al. 2003, 4.4): the body,
// posed and shaped by the articulated fit, is where the template's registration starts. It
// runs on the template's own prepared registration (fit/registration_cache.h: no fit pays the
// preparation twice) and queries the scan target the search built (one per scan). Markers keep
// the skin from sliding along the surface: the scan's own when it has them, otherwise the
// model body's landmark vertices where the model put them (soft markers), since the
// registration's data term alone says nothing about tangential position.
#pragma once
#include <vector>

#include "body/landmarks.h"
#include "fit/fit_summary.h"
#include "fit/registration.h"
#include "mesh/mesh.h"
#include "scan/markers.h"

namespace bodyspace::match {

/// The registration options a refinement runs with: `base` with the stages that bring a
/// template from far away left out, since the refinement starts from the model body, already
/// on the scan (1-2 mm off). Those are the coarse stages; without the scan's own markers
/// (`scan_markers` false) also the marker-led ones, whose markers are then the model body's
/// own landmarks, where it already is: the schedule's last stage alone runs, at full
/// resolution. Measured on bench_match (16 scans each way): leaving out the coarse stages moved
/// no result by more than 0.002 mm and saved the template's decimation (0.33 s a process), the
/// scan's smoothing and a coarse fit (0.3 s); leaving out the marker-led stage moved the
/// markerless medians by under 0.1 mm (one case by 0.2) and saved a factorisation and two
/// solves (0.5 s of 2.6), but with the scan's markers it cost 0.0-0.3 mm a case, so it stays.
/// With the scan's markers the start is not warped through them (FitOptions::marker_warp):
/// the model body was fitted to them already, and the warp moved it by their placement noise
/// (bench_match's prior, ground-truth models, 16 scans: 4.0 / 4.1 -> 3.2 / 3.2 mm).
fit::FitOptions refinement_options(fit::FitOptions base = {}, bool scan_markers = false);

/// The start body's landmark vertices as markers.
std::vector<scan::Marker> soft_markers(const mesh::Points& body, const std::vector<body::Landmark>& landmarks);

/// Registers the template from `start` (template topology, metres, on the scan). `markers` are
/// the scan's, named by the registration's landmarks; empty: the start body's own landmarks as
/// soft markers (or, with a registration whose options use no markers, none). Poor regions are
/// faded as the registration fades them with the scan's markers only (fit::poor_region_weights).
/// A cancel is Termination::cancelled in the summary, as every fit reports it.
/// \throw as fit::Registration::fit.
fit::FitSummary refine(fit::Registration& registration, const mesh::Points& start, const mesh::Mesh& scan, const fit::ScanTarget& target,
                       const std::vector<scan::Marker>& markers, const fit::FitControl& control = {});

}  // namespace bodyspace::match
