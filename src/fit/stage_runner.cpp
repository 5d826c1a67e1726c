#include "fit/stage_runner.h"

#include <chrono>

#include "common/stopwatch.h"
#include "fit/flip_guard.h"
#include "fit/lbfgsb_solver.h"
#include "mesh/geometry.h"

namespace bodyspace::fit {

void LevelState::begin() {
  source_normals = mesh::face_normals(source, topology->triangles);
  masked.assign(static_cast<size_t>(source.rows()), 0);
  if (region.size() == 0) region = topology->region;
  if (topology->solver) topology->solver->reset(source);
}

StageRunner::StageRunner(LevelState& level, const Stage& stage, const FitOptions& options,
                         std::function<bool()> cancelled)
    : level_(level), topo_(*level.topology), stage_(stage), options_(options), cancelled_(std::move(cancelled)) {
  report_.stage = stage;
  correspondence_.max_distance = options.max_distance_m * options.units_per_metre;
  correspondence_.full_confidence = options.full_confidence;
  correspondence_.threads = options.threads;
  // Closest points for every vertex, the weights frozen (renewed by `correspond` between
  // runs): what both solvers iterate on, since weights that jump between 0 and 1 inside a
  // run break a line search and change the fast solver's matrix.
  closest_ = correspondence_;
  closest_.closest_only = true;
}

void StageRunner::apply_mask(std::vector<PointTerm>& cs, Eigen::VectorXd* weights) const {
  for (size_t i = 0; i < cs.size(); ++i)
    if (level_.masked[i]) {
      cs[i].weight = 0;
      if (weights) (*weights)(static_cast<Eigen::Index>(i)) = 0;
    }
}

const std::vector<spatial::ClosestPoint>& StageRunner::closest_at(const mesh::Points& positions) {
  if (closest_positions_.rows() != positions.rows() || closest_positions_ != positions) {
    closest_points(*level_.scan, positions, options_.threads, closest_points_, level_.scan_scale);
    closest_positions_ = positions;
  }
  return closest_points_;
}

std::vector<PointTerm> StageRunner::correspond(const Transforms& X, Eigen::VectorXd* weights) {
  const auto t0 = now();
  const mesh::Points p = apply_transforms(level_.source, X);
  const mesh::Points n = mesh::vertex_normals(p, topo_.triangles);
  auto cs = constraints_from(*level_.scan, closest_at(p), n, level_.region, correspondence_, weights);
  apply_mask(cs, weights);  // masked vertices have no data term
  report_.closest_points_s += seconds_since(t0);
  return cs;
}

std::vector<PointTerm> StageRunner::frozen_data_at(const mesh::Points& positions, const Eigen::VectorXd& frozen) {
  const auto t0 = now();
  auto cs = constraints_from(*level_.scan, closest_at(positions), positions, Eigen::VectorXd(), closest_, nullptr);
  for (size_t i = 0; i < cs.size(); ++i) cs[i].weight *= frozen(static_cast<Eigen::Index>(i));
  report_.closest_points_s += seconds_since(t0);
  return cs;
}

EnergyTerms StageRunner::terms_of(const Transforms& X, const std::vector<PointTerm>& data) const {
  EnergyTerms t;
  t.data = constraint_energy(data, level_.source, X, nullptr);
  t.smooth = smoothness_energy(topo_.edges, X, nullptr);
  t.markers = constraint_energy(level_.markers, level_.source, X, nullptr);
  return t;
}

double StageRunner::energy_of(const Transforms& X, const std::vector<PointTerm>& data) const {
  return terms_of(X, data).total(stage_.alpha, stage_.beta, stage_.gamma);
}

StageSummary StageRunner::run(Transforms& X, Eigen::VectorXd& weights) {
  const auto t_stage = now();
  std::vector<PointTerm> data = correspond(X, &weights);
  if (options_.solver == SolverKind::fast)
    run_fast(X, data, weights);
  else
    run_lbfgsb(X, data, weights);
  if (report_.termination != Termination::cancelled && stage_.alpha != 0 && options_.flip_guard_rings >= 0)
    run_flip_guard(X, data, weights);
  report_.terms = terms_of(X, data);
  report_.energy = report_.terms.total(stage_.alpha, stage_.beta, stage_.gamma);
  report_.seconds = seconds_since(t_stage);
  return report_;
}

// Iterative closest points in two loops. Inner: the data weights frozen, solve with the
// correspondences fixed, then re-find the closest points; with the weights frozen the matrix
// stays the same (one factorisation, then a pair of triangular solves a step) and the
// frozen-weight energy falls monotonically. Outer: renew the weights (hole rims,
// compatibility and confidence at the new closest points), which can move E either way as
// vertices enter and leave the data term; keep the best state and stop after a renewal that
// does not improve on it.
void StageRunner::run_fast(Transforms& X, std::vector<PointTerm>& data, Eigen::VectorXd& weights) {
  QuadraticSolver& solver = *topo_.solver;
  const double min_step = options_.min_step_m * options_.units_per_metre;
  report_.termination = Termination::iteration_limit;
  double best_energy = energy_of(X, data);
  Transforms best_X = X;
  std::vector<PointTerm> best_data = data;
  Eigen::VectorXd best_w = weights;
  bool limit = false;
  mesh::Points positions = apply_transforms(level_.source, X);  // of X, kept in step with it
  while (!limit) {
    if (cancel_requested()) {
      report_.termination = Termination::cancelled;
      return;
    }
    const Eigen::VectorXd frozen = weights;
    double inner = energy_of(X, data);
    // Renew the weights at least every few steps: early on the surface moves far and the
    // vertices that should count change.
    constexpr int kFrozenSteps = 8;
    int steps = 0;
    bool settled = false;  // a step moved the vertices by less than min_step: the stage is done
    for (;;) {
      SolveTimes times;
      Transforms next = solver.solve(data, level_.markers, stage_.alpha, stage_.beta, stage_.gamma, &times, steps > 0);
      report_.assembly_s += times.assembly_s;
      report_.factorize_s += times.factorize_s;
      report_.solve_s += times.solve_s;
      report_.factorizations += times.factorizations;
      ++report_.iterations;
      ++steps;
      if (stage_.alpha == 0) {  // with no data term one solve is the minimum
        X = std::move(next);
        break;
      }
      mesh::Points next_positions = apply_transforms(level_.source, next);
      std::vector<PointTerm> next_data = frozen_data_at(next_positions, frozen);
      const double e = energy_of(next, next_data);
      // Falling by a fraction of E is not enough: with the data term near zero (vertices on
      // a noisy scan) E keeps falling by percents while nothing moves by a micrometre.
      const double step = (next_positions - positions).rowwise().norm().mean();
      positions.swap(next_positions);
      const bool moving = step >= min_step;
      settled = !moving;
      const bool falling = e < inner * (1 - options_.tolerance) && moving;
      X = std::move(next);
      data = std::move(next_data);
      inner = e;
      limit = report_.iterations >= stage_.max_iterations;
      if (limit || steps >= kFrozenSteps || !falling || cancel_requested()) break;
    }
    data = correspond(X, &weights);
    if (stage_.alpha == 0) {
      report_.termination = Termination::solved;
      return;
    }
    const double energy = energy_of(X, data);
    const bool improved = energy < best_energy * (1 - options_.tolerance);
    if (improved) {
      best_energy = energy;
      best_X = X;
      best_data = data;
      best_w = weights;
    }
    if (!improved || settled) {
      report_.termination = improved ? Termination::settled : Termination::converged;
      break;
    }
  }
  if (best_energy < energy_of(X, data)) {
    X = std::move(best_X);
    data = std::move(best_data);
    weights = std::move(best_w);
  }
}

// Closest points are re-found at every evaluation, as the paper did; the weights they earn
// (rims, compatibility, confidence) are frozen for one L-BFGS-B run and renewed between
// runs, since weights that jump from 0 to 1 inside a line search break it.
void StageRunner::run_lbfgsb(Transforms& X, std::vector<PointTerm>& data, Eigen::VectorXd& weights) {
  report_.termination = Termination::converged;
  for (int outer = 0; outer < 4; ++outer) {
    if (cancel_requested()) {
      report_.termination = Termination::cancelled;
      return;
    }
    const Eigen::VectorXd frozen = weights;
    auto data_fn = [&](const Transforms& T) { return frozen_data_at(apply_transforms(level_.source, T), frozen); };
    const auto t0 = now();
    const LbfgsbResult r =
        minimise_lbfgsb(level_.source, topo_.edges, data_fn, level_.markers, stage_.alpha, stage_.beta, stage_.gamma, X,
                        10 * stage_.max_iterations, options_.tolerance);
    report_.solve_s += seconds_since(t0);
    report_.iterations += r.iterations;
    report_.termination = r.stopped.empty() ? Termination::converged : Termination::line_search;
    report_.detail = std::to_string(r.evaluations) + " evaluations" + (r.stopped.empty() ? "" : "; " + r.stopped);
    X = r.X;
    data = correspond(X, &weights);
    if (stage_.alpha == 0) {
      report_.termination = Termination::solved;
      break;
    }
  }
}

// The flip guard at the stage's end (flip_guard.h): the vertices of flipped triangles, with
// rings of neighbours, lose their data term, and the masked region with a margin is solved
// again, a few rounds.
void StageRunner::run_flip_guard(Transforms& X, std::vector<PointTerm>& data, Eigen::VectorXd& weights) {
  constexpr int kGuardMargin = 3;
  auto flipped_at = [&](const Transforms& T) {
    return flipped_triangles(apply_transforms(level_.source, T), topo_.triangles, level_.source_normals);
  };
  for (int round = 0; round < options_.flip_guard_rounds; ++round) {
    const std::vector<int> flipped = flipped_at(X);
    if (round == 0) report_.flipped_before_guard = static_cast<int>(flipped.size());
    if (flipped.empty()) break;
    // Each round reaches two rings further: a flip inside an earlier mask is held by its
    // border, which has to move out.
    report_.masked +=
        mask_around(topo_.triangles, topo_.adjacency, flipped, options_.flip_guard_rings + 2 * round, level_.masked);
    apply_mask(data, &weights);
    // The masked vertices and a margin of their neighbours (with their data) are solved
    // again, the rest held: the exact minimiser over that region, for a small solve.
    std::vector<char> region = level_.masked;
    grow_mask(topo_.adjacency, kGuardMargin, region);
    const auto t0 = now();
    solve_subset(level_.source, topo_.edges, data, stage_.alpha, level_.markers, stage_.beta, stage_.gamma, region, X);
    report_.solve_s += seconds_since(t0);
    data = correspond(X, &weights);
  }
  report_.flipped = static_cast<int>(flipped_at(X).size());
}

}  // namespace bodyspace::fit
