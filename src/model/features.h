// Feature analysis (Allen et al. 2003, section 4.2): a linear map between a body's features
// (height, the cube root of weight, age, any numeric subject column) and its PCA weights,
// M = P F+ over the training bodies (F holds the features and a constant 1). It makes the
// average-looking person with given features, and edits a person by delta-features.
#pragma once
#include <string>
#include <vector>

#include <Eigen/Core>

#include "body/features.h"

namespace bodyspace::model {

/// \pre weights m x k, features m x f (m rows = training bodies, in the same order).
/// \throw Error(usage) when there are fewer bodies than features + 2 or a feature is constant.
body::FeatureMap fit_feature_map(const Eigen::MatrixXd& weights, const Eigen::MatrixXd& features, std::vector<std::string> names);

/// PCA weights of the average person with these features.
Eigen::VectorXd weights_for(const body::FeatureMap& f, const Eigen::VectorXd& features);
/// The change in weights for a change in features (delta p = M delta f).
Eigen::VectorXd delta_weights(const body::FeatureMap& f, const Eigen::VectorXd& delta_features);

}  // namespace bodyspace::model
