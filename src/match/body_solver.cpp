#include "match/body_solver.h"

#include <memory>

#include <ceres/ceres.h>

#include "common/errors.h"

namespace bodyspace::match {

namespace {
// The shared work of one evaluation point: the joints' motions, computed once before Ceres
// evaluates the terms (in any order, from any thread) that read them.
class SharedState : public ceres::EvaluationCallback {
 public:
  SharedState(const ArticulatedBody& body, BodyParameters& p) : body_(body), p_(p) {}
  void PrepareForEvaluation(bool, bool new_point) override {
    if (new_point || !ready_) body_.set(p_, state_), ready_ = true;
  }
  const ArticulatedBody::State& state() const { return state_; }

 private:
  const ArticulatedBody& body_;
  BodyParameters& p_;
  ArticulatedBody::State state_;
  bool ready_ = false;
};

class PointCost : public ceres::CostFunction {
 public:
  PointCost(const ArticulatedBody& body, const SharedState& shared, const PointTerm& term)
      : body_(body), shared_(shared), term_(term), metric_(term.metric()) {
    set_num_residuals(3);
    mutable_parameter_block_sizes()->push_back(body.layout().size());
  }
  bool Evaluate(double const* const*, double* residuals, double** jacobians) const override {
    const auto& s = shared_.state();
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    const bool want = jacobians && jacobians[0];
    const int P = body_.layout().size();
    thread_local Eigen::Matrix<double, 3, Eigen::Dynamic> one, sum;
    if (want) sum.setZero(3, P), one.resize(3, P);
    for (int i = 0; i < term_.count; ++i) {
      if (want) {
        x += term_.coeff[i] * body_.vertex(s, term_.vertex[i], one);
        sum += term_.coeff[i] * one;
      } else {
        x += term_.coeff[i] * body_.vertex(s, term_.vertex[i]);
      }
    }
    Eigen::Map<Eigen::Vector3d> r(residuals);
    r = metric_ * (x - term_.target.transpose());
    if (want) Eigen::Map<Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor>>(jacobians[0], 3, P) = metric_ * sum;
    return true;
  }

 private:
  const ArticulatedBody& body_;
  const SharedState& shared_;
  PointTerm term_;
  Eigen::Matrix3d metric_;  // A, once
};

// The Gaussian prior: p_j / sigma_j for the shape, theta / sigma_pose for the joints.
class PriorCost : public ceres::CostFunction {
 public:
  PriorCost(const ArticulatedBody& body, const SolveOptions& o) : layout_(body.layout()) {
    const int k = layout_.components, pose = 3 * (layout_.joints - 1);
    scale_ = Eigen::VectorXd::Zero(k + pose);
    scale_.head(pose).setConstant(1.0 / o.pose_sigma_rad);
    scale_.tail(k) = std::sqrt(o.shape_prior) * body.variances().cwiseSqrt().cwiseInverse();
    set_num_residuals(k + pose);
    mutable_parameter_block_sizes()->push_back(layout_.size());
  }
  bool Evaluate(double const* const* x, double* residuals, double** jacobians) const override {
    const auto n = scale_.size();
    Eigen::Map<Eigen::VectorXd> r(residuals, n);
    r = scale_.cwiseProduct(Eigen::Map<const Eigen::VectorXd>(x[0] + ParameterLayout::kPose, n));
    if (jacobians && jacobians[0]) {
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(jacobians[0], n, layout_.size());
      J.setZero();
      for (Eigen::Index i = 0; i < n; ++i) J(i, ParameterLayout::kPose + i) = scale_(i);
    }
    return true;
  }
  double cost(const Eigen::VectorXd& x) const {
    return 0.5 * scale_.cwiseProduct(x.segment(ParameterLayout::kPose, scale_.size())).squaredNorm();
  }

 private:
  ParameterLayout layout_;
  Eigen::VectorXd scale_;
};

class CancelCallback : public ceres::IterationCallback {
 public:
  explicit CancelCallback(const std::function<bool()>& cancelled) : cancelled_(cancelled) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    if (cancelled_ && cancelled_()) {
      was_cancelled = true;
      return ceres::SOLVER_ABORT;
    }
    return ceres::SOLVER_CONTINUE;
  }
  bool was_cancelled = false;

 private:
  const std::function<bool()>& cancelled_;
};

ceres::LossFunction* loss_of(const TermGroup& g) {
  switch (g.loss) {
    case Loss::huber: return new ceres::HuberLoss(g.loss_scale);
    case Loss::cauchy: return new ceres::CauchyLoss(g.loss_scale);
    case Loss::squared: break;
  }
  return nullptr;
}
}  // namespace

double prior_cost(const ArticulatedBody& body, const BodyParameters& p, const SolveOptions& options) {
  return PriorCost(body, options).cost(p.x);
}

SolveSummary solve_body(const ArticulatedBody& body, BodyParameters& p, const std::vector<TermGroup>& groups, const SolveOptions& o) {
  const ParameterLayout& L = body.layout();
  if (p.x.size() != L.size()) throw_internal("solve_body: parameter vector of the wrong size");
  SharedState shared(body, p);
  ceres::Problem::Options po;
  po.evaluation_callback = &shared;
  ceres::Problem problem(po);
  double* x = p.x.data();
  for (const TermGroup& g : groups) {
    for (const PointTerm& t : g.terms) problem.AddResidualBlock(new PointCost(body, shared, t), loss_of(g), x);
  }
  problem.AddResidualBlock(new PriorCost(body, o), nullptr, x);
  std::vector<int> held;
  if (!o.solve_rotation)
    for (int i = 0; i < 3; ++i) held.push_back(ParameterLayout::kRotation + i);
  if (!o.solve_scale) held.push_back(ParameterLayout::kScale);
  if (!o.solve_pose)
    for (int i = ParameterLayout::kPose; i < L.shape(); ++i) held.push_back(i);
  const int free_shape = !o.solve_shape ? 0 : o.free_components < 0 ? L.components : std::min(o.free_components, L.components);
  for (int i = L.shape() + free_shape; i < L.size(); ++i) held.push_back(i);
  if (!held.empty()) problem.SetManifold(x, new ceres::SubsetManifold(L.size(), held));

  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  so.max_num_iterations = o.max_iterations;
  so.num_threads = std::max(1, o.threads);
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.function_tolerance = o.function_tolerance;
  so.parameter_tolerance = o.parameter_tolerance;
  CancelCallback cancel(o.cancelled);
  if (o.cancelled) so.callbacks.push_back(&cancel);
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  SolveSummary out;
  out.initial_cost = summary.initial_cost;
  out.final_cost = summary.final_cost;
  out.iterations = static_cast<int>(summary.iterations.size());
  out.termination = cancel.was_cancelled                                     ? fit::Termination::cancelled
                    : summary.termination_type == ceres::NO_CONVERGENCE ? fit::Termination::iteration_limit
                                                                        : fit::Termination::converged;
  return out;
}

}  // namespace bodyspace::match
