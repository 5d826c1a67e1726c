#include "match/body_solver.h"

#include <memory>
#include <vector>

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

// The parameter vector cut into Ceres parameter blocks along the layout (rotation,
// translation, scale, the joints, the free and the held shape weights), so that a block the
// solve holds is constant in Ceres' sense and leaves the Jacobian. (One block held through a
// SubsetManifold cost a dense 3 x P by P x P' product in every term's every evaluation: a
// fifth of a markerless fit's time, measured.)
struct ParameterBlocks {
  std::vector<int> offset, size;
  std::vector<bool> held;
};

class PointCost : public ceres::CostFunction {
 public:
  PointCost(const ArticulatedBody& body, const SharedState& shared, const PointTerm& term, const ParameterBlocks& blocks)
      : body_(body), shared_(shared), term_(term), metric_(term.metric()), blocks_(blocks) {
    set_num_residuals(3);
    for (int size : blocks.size) mutable_parameter_block_sizes()->push_back(size);
  }
  bool Evaluate(double const* const*, double* residuals, double** jacobians) const override {
    const auto& s = shared_.state();
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    bool want = false;
    for (size_t b = 0; jacobians && b < blocks_.size.size(); ++b) want = want || jacobians[b];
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
    for (size_t b = 0; want && b < blocks_.size.size(); ++b)
      if (jacobians[b])
        Eigen::Map<Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor>>(jacobians[b], 3, blocks_.size[b]) =
            metric_ * sum.middleCols(blocks_.offset[b], blocks_.size[b]);
    return true;
  }

 private:
  const ArticulatedBody& body_;
  const SharedState& shared_;
  PointTerm term_;
  Eigen::Matrix3d metric_;  // A, once
  const ParameterBlocks& blocks_;
};

// The Gaussian prior: p_j / sigma_j for the shape, theta / sigma_pose for the joints. It reads
// the blocks from the joints on (`first` is the joints' block; those after it are the shape's).
class PriorCost : public ceres::CostFunction {
 public:
  PriorCost(const ArticulatedBody& body, const SolveOptions& o, const ParameterBlocks& blocks, size_t first)
      : layout_(body.layout()), blocks_(blocks), first_(first) {
    const int k = layout_.components, pose = 3 * (layout_.joints - 1);
    scale_ = Eigen::VectorXd::Zero(k + pose);
    scale_.head(pose).setConstant(1.0 / o.pose_sigma_rad);
    scale_.tail(k) = std::sqrt(o.shape_prior) * body.variances().cwiseSqrt().cwiseInverse();
    set_num_residuals(k + pose);
    for (size_t b = first; b < blocks.size.size(); ++b) mutable_parameter_block_sizes()->push_back(blocks.size[b]);
  }
  bool Evaluate(double const* const* x, double* residuals, double** jacobians) const override {
    const auto n = scale_.size();
    Eigen::Map<Eigen::VectorXd> r(residuals, n);
    for (size_t b = first_; b < blocks_.size.size(); ++b) {
      const int at = blocks_.offset[b] - ParameterLayout::kPose, size = blocks_.size[b];
      r.segment(at, size) = scale_.segment(at, size).cwiseProduct(Eigen::Map<const Eigen::VectorXd>(x[b - first_], size));
      if (!jacobians || !jacobians[b - first_]) continue;
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(jacobians[b - first_], n, size);
      J.setZero();
      for (int i = 0; i < size; ++i) J(at + i, i) = scale_(at + i);
    }
    return true;
  }
  double cost(const Eigen::VectorXd& x) const {
    return 0.5 * scale_.cwiseProduct(x.segment(ParameterLayout::kPose, scale_.size())).squaredNorm();
  }

 private:
  ParameterLayout layout_;
  const ParameterBlocks& blocks_;
  size_t first_;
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

// The blocks of this solve: what it holds is a block of its own.
ParameterBlocks parameter_blocks(const ParameterLayout& L, const SolveOptions& o) {
  const int free_shape = !o.solve_shape ? 0 : o.free_components < 0 ? L.components : std::min(o.free_components, L.components);
  ParameterBlocks b;
  auto add = [&](int offset, int size, bool held) {
    if (size <= 0) return;
    b.offset.push_back(offset), b.size.push_back(size), b.held.push_back(held);
  };
  add(ParameterLayout::kRotation, 3, !o.solve_rotation);
  add(ParameterLayout::kTranslation, 3, false);
  add(ParameterLayout::kScale, 1, !o.solve_scale);
  add(ParameterLayout::kPose, L.shape() - ParameterLayout::kPose, !o.solve_pose);
  add(L.shape(), free_shape, false);
  add(L.shape() + free_shape, L.components - free_shape, true);
  return b;
}
}  // namespace

double prior_cost(const ArticulatedBody& body, const BodyParameters& p, const SolveOptions& options) {
  const ParameterBlocks blocks = parameter_blocks(body.layout(), options);
  return PriorCost(body, options, blocks, 3).cost(p.x);
}

SolveSummary solve_body(const ArticulatedBody& body, BodyParameters& p, const std::vector<TermGroup>& groups, const SolveOptions& o) {
  const ParameterLayout& L = body.layout();
  if (p.x.size() != L.size()) throw_internal("solve_body: parameter vector of the wrong size");
  SharedState shared(body, p);
  ceres::Problem::Options po;
  po.evaluation_callback = &shared;
  ceres::Problem problem(po);
  const ParameterBlocks blocks = parameter_blocks(L, o);
  std::vector<double*> x;
  for (int offset : blocks.offset) x.push_back(p.x.data() + offset);
  for (const TermGroup& g : groups) {
    for (const PointTerm& t : g.terms) problem.AddResidualBlock(new PointCost(body, shared, t, blocks), loss_of(g), x);
  }
  // The prior reads the joints' block and the shape's (the fourth on: rotation, translation
  // and scale always have one each).
  if (x.size() > 3) problem.AddResidualBlock(new PriorCost(body, o, blocks, 3), nullptr, std::vector<double*>(x.begin() + 3, x.end()));
  for (size_t b = 0; b < blocks.held.size(); ++b)
    if (blocks.held[b]) problem.SetParameterBlockConstant(x[b]);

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
