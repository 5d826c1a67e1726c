// ISO 20685-1's test of a measuring method: for each measurement, the differences between the
// method and a reference over a set of people, and whether the 95 % confidence interval of
// their mean lies within the standard's maximum allowable error for that kind of measurement
// (the way the standard judges a body scanner against a tape). The same judgement serves the
// calibration (app/calibration.h), the benches and the docs' figures.
#pragma once
#include <string>
#include <string_view>
#include <vector>

#include "anthropometry/definitions.h"

namespace bodyspace::anthropometry {

/// ISO 20685-1's classes of measurement, with their maximum allowable errors.
enum class IsoClass {
  height,       ///< body heights: 4 mm
  breadth,      ///< breadths and depths: 4 mm
  small_girth,  ///< the neck's and the limbs' girths: 4 mm
  large_girth,  ///< the trunk's and the thigh's girths: 9 mm
  length,       ///< segment lengths (the arm, the back, the crotch): 5 mm
  head,         ///< head dimensions: 2 mm
};

std::string_view to_string(IsoClass c);

/// The class of a measurement of the set: heights by kind; girths by where they are taken
/// (chest, underbust, waist, high hip, hip and thigh are large, the head's is a head
/// dimension, the rest small); distances and the back's width are breadths; paths and arcs
/// along the skin are lengths.
IsoClass iso_class(const MeasurementDefinition& d);

/// The class's maximum allowable error, metres.
double iso_allowance_m(IsoClass c);

/// The differences (method minus reference, metres) of one measurement over a set of people,
/// summarised as ISO 20685-1 reads them.
struct Agreement {
  int people = 0;
  double mean_m = 0;      ///< the mean difference (the method's bias)
  double sd_m = 0;        ///< their standard deviation (n - 1)
  double ci95_half_m = 0; ///< half the 95 % interval of the mean: t(0.975, n - 1) sd / sqrt(n)
  double mean_abs_m = 0;
  /// Whether [mean - half, mean + half] lies within [-allowance, +allowance].
  bool within(double allowance_m) const;
};

/// \throw Error(data) for fewer than 2 differences (no interval) or one that is not finite.
Agreement agreement(const std::vector<double>& differences_m);

/// Student's t distribution's 0.975 quantile with `degrees_of_freedom` (>= 1).
double t_975(int degrees_of_freedom);

}  // namespace bodyspace::anthropometry
