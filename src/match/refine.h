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

/// The registration options a refinement runs with: `base` with its schedule's low-resolution
/// stages left out. The coarse-to-fine start exists to bring the template from far away; the
/// refinement starts from the model body, already on the scan (1-2 mm off), so the coarse
/// stages moved the result by 0.002 mm (markerless, the posed-men test's newcomer) while costing
/// the template's decimation (0.33 s a process), the scan's smoothing and a coarse fit
/// (0.3 s a fit), measured.
fit::FitOptions refinement_options(fit::FitOptions base = {});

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
