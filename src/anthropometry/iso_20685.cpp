#include "anthropometry/iso_20685.h"

#include <cmath>
#include <set>

#include <boost/math/distributions/students_t.hpp>

#include "common/errors.h"

namespace bodyspace::anthropometry {

std::string_view to_string(IsoClass c) {
  switch (c) {
    case IsoClass::height: return "height";
    case IsoClass::breadth: return "breadth";
    case IsoClass::small_girth: return "small girth";
    case IsoClass::large_girth: return "large girth";
    case IsoClass::length: return "length";
    case IsoClass::head: return "head";
  }
  return "?";
}

IsoClass iso_class(const MeasurementDefinition& d) {
  switch (d.kind) {
    case MeasurementKind::height: return IsoClass::height;
    case MeasurementKind::distance:
    case MeasurementKind::back_width: return IsoClass::breadth;
    case MeasurementKind::path:
    case MeasurementKind::arc: return IsoClass::length;
    case MeasurementKind::girth: break;
  }
  // ISO 20685-1 gives the trunk's circumferences twice the limbs' allowance: a tape around
  // a trunk follows a longer, softer path. The thigh's girth is as long as a small waist's.
  static const std::set<std::string, std::less<>> large = {"chest_girth", "underbust_girth", "waist_girth",
                                                           "high_hip_girth", "hip_girth", "thigh_girth"};
  if (large.count(d.name)) return IsoClass::large_girth;
  if (d.name == "head_girth") return IsoClass::head;
  return IsoClass::small_girth;
}

double iso_allowance_m(IsoClass c) {
  switch (c) {
    case IsoClass::height:
    case IsoClass::breadth:
    case IsoClass::small_girth: return 0.004;
    case IsoClass::large_girth: return 0.009;
    case IsoClass::length: return 0.005;
    case IsoClass::head: return 0.002;
  }
  return 0;
}

bool Agreement::within(double allowance_m) const {
  return mean_m - ci95_half_m >= -allowance_m && mean_m + ci95_half_m <= allowance_m;
}

double t_975(int degrees_of_freedom) {
  if (degrees_of_freedom < 1) throw_internal("t_975: " + std::to_string(degrees_of_freedom) + " degrees of freedom");
  return boost::math::quantile(boost::math::students_t_distribution<double>(degrees_of_freedom), 0.975);
}

Agreement agreement(const std::vector<double>& differences_m) {
  const auto n = static_cast<int>(differences_m.size());
  if (n < 2) throw_data("an agreement needs the differences of at least 2 people, not " + std::to_string(n));
  Agreement a;
  a.people = n;
  for (double d : differences_m) {
    if (!std::isfinite(d)) throw_data("a difference that is not a number");
    a.mean_m += d;
    a.mean_abs_m += std::abs(d);
  }
  a.mean_m /= n;
  a.mean_abs_m /= n;
  double ss = 0;
  for (double d : differences_m) ss += (d - a.mean_m) * (d - a.mean_m);
  a.sd_m = std::sqrt(ss / (n - 1));
  a.ci95_half_m = t_975(n - 1) * a.sd_m / std::sqrt(static_cast<double>(n));
  return a;
}

}  // namespace bodyspace::anthropometry
