// One stage of the registration at one resolution (internal to fit/): iterative closest
// points with the fast solver or L-BFGS-B, the weight renewals, and the flip guard at the
// stage's end. The Registration owns the levels and runs the schedule's stages through it.
#pragma once
#include <Eigen/Core>
#include <functional>
#include <utility>
#include <vector>

#include "fit/correspondence.h"
#include "fit/energy.h"
#include "fit/fast_solver.h"
#include "fit/fit_options.h"
#include "fit/fit_summary.h"
#include "mesh/topology.h"

namespace bodyspace::fit {

/// What a resolution keeps for every fit of one template: its triangles, smoothness edges
/// (with the fold edges), region factors, adjacency and the fast solver's pattern.
struct LevelTopology {
  mesh::Triangles triangles;
  std::vector<std::pair<int, int>> edges;
  Eigen::VectorXd region;
  mesh::Adjacency adjacency;
  std::unique_ptr<QuadraticSolver> solver;  ///< fast solver only; analysed at its first factorisation
  int vertex_count() const { return static_cast<int>(region.size()); }
};

/// One fit at one resolution: the source the transforms act on, the markers as constraints,
/// the scan as seen at this level, and the flip guard's mask.
struct LevelState {
  const LevelTopology* topology = nullptr;
  mesh::Points source;
  mesh::Points source_normals;  ///< face normals of the source: what "flipped" is measured against
  std::vector<PointTerm> markers;
  const ScanTarget* scan = nullptr;
  double scan_scale = 1;  ///< working units per the scan target's unit
  /// Each vertex's data weight from the poor regions (poor_region_weights of the topology's
  /// factors, at this fit's floor).
  Eigen::VectorXd region;
  /// Vertices whose data term is switched off for the rest of this level because a triangle
  /// of theirs came out flipped: they are filled from the template.
  std::vector<char> masked;

  /// \pre topology and source are set: computes the source normals, clears the mask, and
  ///      hands the source to the fast solver; an empty `region` becomes the topology's.
  void begin();
};

class StageRunner {
 public:
  /// `cancelled` (may be empty) is polled between iterations.
  StageRunner(LevelState& level, const Stage& stage, const FitOptions& options, std::function<bool()> cancelled);

  /// Runs the stage from X (updated in place); `weights` carries the data weights between
  /// the stages of a resolution.
  StageSummary run(Transforms& X, Eigen::VectorXd& weights);

 private:
  std::vector<PointTerm> correspond(const Transforms& X, Eigen::VectorXd* weights);
  std::vector<PointTerm> frozen_data_at(const mesh::Points& positions, const Eigen::VectorXd& frozen);
  /// The closest points at `positions`, found once: a frozen-weight step and the weight
  /// renewal that follows it ask for the same positions.
  const std::vector<spatial::ClosestPoint>& closest_at(const mesh::Points& positions);
  EnergyTerms terms_of(const Transforms& X, const std::vector<PointTerm>& data) const;
  double energy_of(const Transforms& X, const std::vector<PointTerm>& data) const;
  void apply_mask(std::vector<PointTerm>& cs, Eigen::VectorXd* weights) const;
  bool cancel_requested() const { return cancelled_ && cancelled_(); }
  void run_fast(Transforms& X, std::vector<PointTerm>& data, Eigen::VectorXd& weights);
  void run_lbfgsb(Transforms& X, std::vector<PointTerm>& data, Eigen::VectorXd& weights);
  void run_flip_guard(Transforms& X, std::vector<PointTerm>& data, Eigen::VectorXd& weights);

  LevelState& level_;
  const LevelTopology& topo_;
  Stage stage_;
  const FitOptions& options_;
  std::function<bool()> cancelled_;
  CorrespondenceOptions correspondence_;  ///< the data term's rules (rims, normals, confidence, regions)
  CorrespondenceOptions closest_;         ///< closest points alone, for the frozen-weight steps
  StageSummary report_;
  mesh::Points closest_positions_;                 ///< where closest_ was found
  std::vector<spatial::ClosestPoint> closest_points_;
};

}  // namespace bodyspace::fit
