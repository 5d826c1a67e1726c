#include "model/evaluation.h"

#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

#include "common/errors.h"
#include "common/random.h"
#include "common/table.h"

namespace bodyspace::model {
namespace {
void mean_sd(const std::vector<double>& v, double& mean, double& sd) {
  mean = 0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  double ss = 0;
  for (double x : v) ss += (x - mean) * (x - mean);
  sd = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0;
}

void check_sizes(Eigen::Index m, const EvaluationOptions& o) {
  if (m < 3) throw_usage("evaluating a model needs at least 3 bodies, got " + std::to_string(m));
  if (o.max_components < 1 || o.max_components >= m - 1)
    throw_usage("evaluation up to " + std::to_string(o.max_components) + " components needs more than " +
                std::to_string(o.max_components + 1) + " bodies; there are " + std::to_string(m) + ", so at most " +
                std::to_string(std::max<Eigen::Index>(1, m - 2)) + " components");
}

// Everything from the centred Gram matrix G of m bodies of n vertices.
Evaluation evaluate_gram(const Eigen::MatrixXd& G, double n, const EvaluationOptions& o) {
  const auto m = G.rows();
  const int K = o.max_components;
  Evaluation e;
  // Full model: eigenpairs of G.
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> full(G);
  const Eigen::VectorXd lambda = full.eigenvalues().reverse().cwiseMax(0);
  const Eigen::MatrixXd V = full.eigenvectors().rowwise().reverse();
  const double total = lambda.sum();
  // Generalisation: leave each body out, rebuild from the rest, reconstruct it.
  std::vector<std::vector<double>> gen(static_cast<size_t>(K));
  const auto mt = m - 1;
  for (Eigen::Index i = 0; i < m; ++i) {
    std::vector<Eigen::Index> rest;
    for (Eigen::Index j = 0; j < m; ++j)
      if (j != i) rest.push_back(j);
    Eigen::MatrixXd Ktt(mt, mt);
    Eigen::VectorXd kti(mt);
    for (Eigen::Index a = 0; a < mt; ++a) {
      kti(a) = G(rest[static_cast<size_t>(a)], i);
      for (Eigen::Index b = 0; b < mt; ++b) Ktt(a, b) = G(rest[static_cast<size_t>(a)], rest[static_cast<size_t>(b)]);
    }
    // Centre on the training mean: C K C with C = I - 11^T / mt.
    const Eigen::VectorXd row_mean = Ktt.rowwise().mean();
    const double all_mean = row_mean.mean();
    Eigen::MatrixXd Gt = Ktt;
    Gt.colwise() -= row_mean;
    Gt.rowwise() -= row_mean.transpose();
    Gt.array() += all_mean;
    // X_T (x_i - mu_T), centred: inner products of the left-out body with the training bodies.
    const double kti_mean = kti.mean();
    const Eigen::VectorXd a = (kti - row_mean).array() - (kti_mean - all_mean);
    const double d2 = G(i, i) - 2 * kti_mean + all_mean;  // ||x_i - mu_T||^2
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Gt);
    const Eigen::VectorXd l = es.eigenvalues().reverse();
    const Eigen::MatrixXd v = es.eigenvectors().rowwise().reverse();
    double explained = 0;
    for (int k = 0; k < K; ++k) {
      if (l(k) > 0) {
        const double p = v.col(k).dot(a) / std::sqrt(l(k));
        explained += p * p;
      }
      gen[static_cast<size_t>(k)].push_back(1000 * std::sqrt(std::max(0.0, d2 - explained) / n));
    }
  }
  // Specificity: samples of the full model with k components, nearest training body.
  // Training weights P = V sqrt(Lambda); ||s - x_j||^2 = |p|^2 - 2 p.P_j + G_jj.
  const Eigen::MatrixXd P = V.leftCols(K) * lambda.head(K).cwiseSqrt().asDiagonal();
  const Eigen::VectorXd sigma = (lambda.head(K) / static_cast<double>(m - 1)).cwiseSqrt();
  for (int k = 1; k <= K; ++k) {
    Random rng(o.seed + static_cast<std::uint64_t>(k));
    std::vector<double> d;
    for (int s = 0; s < o.samples; ++s) {
      Eigen::VectorXd p(k);
      for (int j = 0; j < k; ++j) p(j) = rng.normal(0, 1) * sigma(j);
      const Eigen::VectorXd dots = P.leftCols(k) * p;
      double best = std::numeric_limits<double>::infinity();
      for (Eigen::Index j = 0; j < m; ++j) best = std::min(best, p.squaredNorm() - 2 * dots(j) + G(j, j));
      d.push_back(1000 * std::sqrt(std::max(0.0, best) / n));
    }
    double mean = 0, sd = 0;
    e.k.push_back(k);
    e.compactness.push_back(total > 0 ? lambda.head(k).sum() / total : 0);
    mean_sd(gen[static_cast<size_t>(k - 1)], mean, sd);
    e.generalisation_mm.push_back(mean);
    e.generalisation_sd_mm.push_back(sd);
    mean_sd(d, mean, sd);
    e.specificity_mm.push_back(mean);
    e.specificity_sd_mm.push_back(sd);
  }
  return e;
}
}  // namespace

Evaluation evaluate_model(const body::BodyMatrix& bodies, const EvaluationOptions& o) {
  check_sizes(bodies.rows(), o);
  Eigen::VectorXd mu;
  return evaluate_gram(centred_gram(bodies, mu), static_cast<double>(bodies.cols()) / 3.0, o);
}

Evaluation evaluate_model(const BodySource& bodies, const EvaluationOptions& o) {
  check_sizes(bodies.count(), o);
  return evaluate_gram(centred_gram(bodies), static_cast<double>(bodies.dimension()) / 3.0, o);
}

std::string evaluation_csv(const Evaluation& e) {
  std::string out = "k,compactness,generalisation_mm,generalisation_sd_mm,specificity_mm,specificity_sd_mm\n";
  for (size_t i = 0; i < e.k.size(); ++i)
    out += std::to_string(e.k[i]) + "," + fixed(e.compactness[i], 6) + "," + fixed(e.generalisation_mm[i], 4) + "," +
           fixed(e.generalisation_sd_mm[i], 4) + "," + fixed(e.specificity_mm[i], 4) + "," + fixed(e.specificity_sd_mm[i], 4) + "\n";
  return out;
}

}  // namespace bodyspace::model
