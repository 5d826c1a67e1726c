#include "model/features.h"

#include <cmath>

#include <Eigen/Dense>

#include "common/errors.h"

namespace bodyspace::model {


body::FeatureMap fit_feature_map(const Eigen::MatrixXd& weights, const Eigen::MatrixXd& features, std::vector<std::string> names) {
  const auto m = weights.rows(), f = features.cols();
  if (features.rows() != m) throw_internal("fit_feature_map: rows differ");
  if (static_cast<Eigen::Index>(names.size()) != f) throw_internal("fit_feature_map: names differ");
  if (f == 0) throw_usage("a feature map needs at least one feature");
  if (m < f + 2) throw_usage("a feature map of " + std::to_string(f) + " features needs at least " + std::to_string(f + 2) + " bodies");
  Eigen::MatrixXd F(m, f + 1);
  F.leftCols(f) = features;
  F.col(f).setOnes();
  for (Eigen::Index j = 0; j < f; ++j) {
    const double sd = std::sqrt((F.col(j).array() - F.col(j).mean()).square().sum() / static_cast<double>(m - 1));
    if (!(sd > 1e-12 * std::max(1.0, std::abs(F.col(j).mean()))))
      throw_usage("feature '" + names[static_cast<size_t>(j)] + "' is the same for every body: it explains nothing");
  }
  body::FeatureMap out;
  out.names = std::move(names);
  // M = P F+, in least squares: minimise ||F M^T - P|| (column-pivoting QR is the stable pseudoinverse here).
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(F);
  out.map = qr.solve(weights).transpose();
  const Eigen::MatrixXd residual = weights - F * out.map.transpose();
  const double total = (weights.rowwise() - weights.colwise().mean()).squaredNorm();
  out.weights_r2 = total > 0 ? 1 - residual.squaredNorm() / total : 0;
  out.residual_covariance = residual.transpose() * residual / static_cast<double>(std::max<Eigen::Index>(1, m - f - 1));
  // How well the body determines each feature: regress the feature on [weights, 1].
  Eigen::MatrixXd W(m, weights.cols() + 1);
  W.leftCols(weights.cols()) = weights;
  W.col(weights.cols()).setOnes();
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> wqr(W);
  out.r2.resize(f);
  for (Eigen::Index j = 0; j < f; ++j) {
    const Eigen::VectorXd y = features.col(j);
    const Eigen::VectorXd fit = W * wqr.solve(y);
    const double ss = (y.array() - y.mean()).square().sum();
    out.r2(j) = ss > 0 ? 1 - (y - fit).squaredNorm() / ss : 0;
  }
  return out;
}

Eigen::VectorXd weights_for(const body::FeatureMap& f, const Eigen::VectorXd& features) {
  if (features.size() + 1 != f.map.cols())
    throw_usage(std::to_string(features.size()) + " features given, the model's map has " + std::to_string(f.map.cols() - 1));
  Eigen::VectorXd x(features.size() + 1);
  x << features, 1;
  return f.map * x;
}

Eigen::VectorXd delta_weights(const body::FeatureMap& f, const Eigen::VectorXd& df) {
  if (df.size() + 1 != f.map.cols())
    throw_usage(std::to_string(df.size()) + " feature changes given, the model's map has " + std::to_string(f.map.cols() - 1));
  return f.map.leftCols(df.size()) * df;
}

}  // namespace bodyspace::model
