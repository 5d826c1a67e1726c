// Text files from the project's data/ folder, compiled into the library.
#pragma once
#include <string_view>

namespace bodyspace::embedded {
/// data/landmarks.csv: the template's landmark set (name,vertex,description).
std::string_view landmarks_csv();
/// data/landmark_rules.csv: the rules that derive data/landmarks.csv from the template.
std::string_view landmark_rules_csv();
/// data/joint_regressor.csv: joints as weighted template vertices (joint,vertex,weight).
std::string_view joint_regressor_csv();
/// data/measurements.json: the measurement set (anthropometry/definitions.h).
std::string_view measurements_json();
}  // namespace bodyspace::embedded
