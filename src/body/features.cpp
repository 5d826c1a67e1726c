#include "body/features.h"

#include <cmath>

namespace bodyspace::body {

double feature_value(const std::string& name, double v) { return name == "weight" ? std::cbrt(v) : v; }

std::string feature_column(const std::string& name) {
  if (name == "height") return "height_m";
  if (name == "weight") return "weight_kg";
  if (name == "age") return "age_years";
  return name;
}

std::string feature_expression(const std::string& name) {
  if (name == "height") return "height_m";
  if (name == "weight") return "cbrt(weight_kg)";
  if (name == "age") return "age_years";
  return name;
}

}  // namespace bodyspace::body
