// A 1-D search for where a function of one variable (here: a girth, or how far a cut's loop
// reaches, as a function of the cut's level) is greatest over an interval. It samples f on a
// grid every kSearchStep, refines the best sample by golden sections between its neighbours,
// and, for plateau_centre, finds by bisection the two ends of the span of levels within a
// tolerance of the greatest value and returns the span's middle. f may return NaN (a cut
// that misses the body): such values are never the greatest. f is evaluated in a fixed order,
// so the same f gives the same result to the last digit.
#pragma once
#include <functional>
#include <limits>
#include <optional>
#include <vector>

namespace bodyspace::anthropometry {

/// The grid step of the search (metres of level): a girth at its extreme hardly changes over
/// a millimetre, so the golden sections refine to a fortieth of it, a flat extreme's ends by
/// bisection to a sixteenth.
constexpr double kSearchStep = 0.008;

/// The greatest value found and where, with the grid's samples (f at lo + i * step).
struct Peak {
  double at = std::numeric_limits<double>::quiet_NaN();
  double value = std::numeric_limits<double>::quiet_NaN();
  double lo = 0, step = 0;
  std::vector<double> samples;
};

/// The greatest value of f over [lo, hi] (either order), and where; nothing when f is NaN
/// at every grid point.
std::optional<Peak> find_peak(double lo, double hi, const std::function<double(double)>& f);

/// The middle of the levels where f comes within `tolerance` of its greatest value in
/// [lo, hi]: where the extreme is flat (a waist, a buttock's curve, a man's chest) its peak
/// wanders with every millimetre of a fit's noise, while the span of levels near it does not.
/// Nothing when find_peak finds nothing.
std::optional<double> plateau_centre(double lo, double hi, const std::function<double(double)>& f, double tolerance);

}  // namespace bodyspace::anthropometry
