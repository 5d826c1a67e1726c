// A body's features as a shape model uses them (Allen et al. 2003, section 4.2): height, the
// cube root of weight, age, or any numeric subject column, and the linear map from features to
// a model's weights. model/features.h fits the map; store/ keeps it and reads the features.
#pragma once
#include <string>
#include <vector>

#include <Eigen/Core>

namespace bodyspace::body {

struct FeatureMap {
  std::vector<std::string> names;  ///< as given ("height", "weight", "age", or a column)
  Eigen::MatrixXd map;             ///< k x (f + 1): weights = map * [features; 1]
  Eigen::VectorXd r2;              ///< per feature: R^2 of predicting it from the body weights
  double weights_r2 = 0;           ///< the share of the weights' variance the features explain
  /// k x k: the covariance of the weights the features leave unexplained (the residuals of
  /// the map over the training bodies): what varies among people of the same features.
  /// Empty for models stored before it was kept.
  Eigen::MatrixXd residual_covariance;
};

/// The value a feature takes for a subject column value: "weight" is the cube root of
/// weight_kg (volume scales with the cube of length); others are as they are.
double feature_value(const std::string& name, double column_value);
/// The subject column a feature reads ("height" -> height_m, "weight" -> weight_kg, "age" ->
/// age_years, else the name itself).
std::string feature_column(const std::string& name);

/// The SQL expression over subject columns that a feature name stands for: the legacy
/// names "height", "weight", "age" are height_m, cbrt(weight_kg), age_years; any other name
/// (a column, or an expression given to CREATE MODEL) is its own expression.
std::string feature_expression(const std::string& name);

}  // namespace bodyspace::body
