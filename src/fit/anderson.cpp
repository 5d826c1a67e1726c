#include "fit/anderson.h"

#include <Eigen/Dense>

namespace bodyspace::fit {

void AndersonAccelerator::reset() {
  last_g_.resize(0);
  last_f_.resize(0);
  dg_.clear();
  df_.clear();
}

Eigen::VectorXd AndersonAccelerator::next(const Eigen::VectorXd& u, const Eigen::VectorXd& g) {
  const Eigen::VectorXd f = g - u;
  if (last_f_.size() == f.size()) {
    df_.push_back(f - last_f_);
    dg_.push_back(g - last_g_);
    if (static_cast<int>(df_.size()) > memory_) {
      df_.pop_front();
      dg_.pop_front();
    }
  }
  last_f_ = f;
  last_g_ = g;
  if (df_.empty()) return g;
  const auto m = static_cast<Eigen::Index>(df_.size());
  // theta = argmin || f - dF theta || through the (small) normal equations, regularised.
  Eigen::MatrixXd gram(m, m);
  Eigen::VectorXd rhs(m);
  for (Eigen::Index i = 0; i < m; ++i) {
    rhs(i) = df_[static_cast<size_t>(i)].dot(f);
    for (Eigen::Index j = 0; j <= i; ++j) gram(i, j) = gram(j, i) = df_[static_cast<size_t>(i)].dot(df_[static_cast<size_t>(j)]);
  }
  gram.diagonal().array() += 1e-10 * gram.diagonal().maxCoeff() + 1e-300;
  const Eigen::VectorXd theta = gram.ldlt().solve(rhs);
  Eigen::VectorXd out = g;
  for (Eigen::Index i = 0; i < m; ++i) out -= theta(i) * dg_[static_cast<size_t>(i)];
  return out;
}

}  // namespace bodyspace::fit
