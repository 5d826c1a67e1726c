#include "fit/registration.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <map>
#include <set>

#include <Eigen/Geometry>

#include "common/blas_threads.h"
#include "common/errors.h"
#include "fit/correspondence.h"
#include "fit/fast_solver.h"
#include "fit/flip_guard.h"
#include "fit/fold_edges.h"
#include "fit/lbfgsb_solver.h"
#include "fit/marker_warp.h"
#include "fit/poor_regions.h"
#include "mesh/decimate.h"
#include "mesh/geometry.h"
#include "mesh/topology.h"

namespace bodyspace::fit {
namespace {


double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// One resolution of the problem: the source vertices, their edges, marker constraints,
// region factors, and the scan as seen at this level.
struct Level {
  mesh::Points source;
  mesh::Triangles triangles;
  std::vector<std::pair<int, int>> edges;
  std::vector<PointConstraint> markers;
  Eigen::VectorXd region;
  const ScanTarget* scan = nullptr;
  mesh::Adjacency adjacency;
  mesh::Points source_normals;  ///< face normals of the source: what "flipped" is measured against
  /// Vertices whose data term is switched off for the rest of this level because a triangle
  /// of theirs came out flipped (see run_stage): they are filled from the template.
  std::vector<char> masked;

  void prepare() {
    adjacency = mesh::vertex_adjacency(triangles, static_cast<int>(source.rows()));
    source_normals = mesh::face_normals(source, triangles);
    masked.assign(static_cast<size_t>(source.rows()), 0);
  }
};

// Taubin's lambda|mu smoothing (a shrink step, then an inflate step): smooths away noise
// and detail for the low-resolution fit without shrinking the limbs, as plain Laplacian
// smoothing would. Rims stay put.
mesh::Mesh smoothed(const mesh::Mesh& scan, int iterations) {
  mesh::Mesh out;
  out.positions = scan.positions;
  out.triangles = scan.triangles;
  out.confidence = scan.confidence;
  if (iterations <= 0) return out;
  const int n = scan.vertex_count();
  const mesh::Adjacency adj = mesh::vertex_adjacency(scan.triangles, n);
  const auto rim = mesh::boundary_vertices(scan.triangles, n);
  mesh::Points next = out.positions;
  auto step = [&](double factor) {
    for (int v = 0; v < n; ++v) {
      const int b = adj.offsets[static_cast<size_t>(v)], e = adj.offsets[static_cast<size_t>(v) + 1];
      if (rim[static_cast<size_t>(v)] || b == e) {
        next.row(v) = out.positions.row(v);
        continue;
      }
      Eigen::RowVector3d c = Eigen::RowVector3d::Zero();
      for (int k = b; k < e; ++k) c += out.positions.row(adj.neighbors[static_cast<size_t>(k)]);
      next.row(v) = out.positions.row(v) + factor * (c / static_cast<double>(e - b) - out.positions.row(v));
    }
    out.positions.swap(next);
  };
  for (int it = 0; it < iterations; ++it) {
    step(0.5);
    step(-0.53);
  }
  return out;
}

void run_stage(Level& level, const Stage& stage, const FitOptions& o, Transforms& X, QuadraticSolver* fast,
               StageReport& report, Eigen::VectorXd& weights) {
  const auto t_stage = std::chrono::steady_clock::now();
  report.stage = stage;
  CorrespondenceOptions co;
  const double kWorkScale = o.units_per_metre;
  co.max_distance = o.max_distance_m * kWorkScale;
  co.full_confidence = o.full_confidence;
  co.threads = o.threads;
  // Vertices the flip guard masked have no data term (weights 0 in `cs` and in `w`).
  auto apply_mask = [&](std::vector<PointConstraint>& cs, Eigen::VectorXd* w) {
    for (size_t i = 0; i < cs.size(); ++i)
      if (level.masked[i]) {
        cs[i].weight = 0;
        if (w) (*w)(static_cast<Eigen::Index>(i)) = 0;
      }
  };
  auto correspond = [&](const Transforms& T, Eigen::VectorXd* w) {
    const auto t0 = std::chrono::steady_clock::now();
    const mesh::Points p = apply_transforms(level.source, T);
    const mesh::Points n = mesh::vertex_normals(p, level.triangles);
    auto cs = data_constraints(*level.scan, p, n, level.region, co, w);
    apply_mask(cs, w);
    report.closest_points_s += since(t0);
    return cs;
  };
  auto terms_of = [&](const Transforms& T, const std::vector<PointConstraint>& data) {
    EnergyTerms t;
    t.data = constraint_energy(data, level.source, T, nullptr);
    t.smooth = smoothness_energy(level.edges, T, nullptr);
    t.markers = constraint_energy(level.markers, level.source, T, nullptr);
    return t;
  };
  // Closest points for every vertex, the weights frozen (renewed by `correspond` between
  // runs): what both solvers iterate on, since weights that jump between 0 and 1 inside a
  // run break a line search and change the fast solver's matrix.
  CorrespondenceOptions closest = co;
  closest.closest_only = true;
  auto frozen_data_at = [&](const mesh::Points& p, const Eigen::VectorXd& frozen) {
    const auto t0 = std::chrono::steady_clock::now();
    auto cs = data_constraints(*level.scan, p, p, Eigen::VectorXd(), closest, nullptr);
    for (size_t i = 0; i < cs.size(); ++i) cs[i].weight *= frozen(static_cast<Eigen::Index>(i));
    report.closest_points_s += since(t0);
    return cs;
  };
  auto frozen_data = [&](const Transforms& T, const Eigen::VectorXd& frozen) {
    return frozen_data_at(apply_transforms(level.source, T), frozen);
  };
  // The flip guard (flip_guard.h): masks the vertices of flipped triangles with `rings`
  // rings of neighbours and switches their data off in `cs`; returns how many were flipped.
  const bool guard_on = stage.alpha != 0 && o.flip_guard_rings >= 0;
  auto flipped_at = [&](const Transforms& T) {
    return flipped_triangles(apply_transforms(level.source, T), level.triangles, level.source_normals);
  };
  auto guard = [&](const Transforms& T, std::vector<PointConstraint>& cs, int rings) {
    if (!guard_on) return 0;
    const std::vector<int> flipped = flipped_at(T);
    if (flipped.empty()) return 0;
    report.masked += mask_around(level.triangles, level.adjacency, flipped, rings, level.masked);
    apply_mask(cs, &weights);
    return static_cast<int>(flipped.size());
  };
  std::vector<PointConstraint> data = correspond(X, &weights);
  if (o.solver == SolverKind::fast) {
    // Iterative closest points in two loops. Inner: the data weights frozen, solve with the
    // correspondences fixed, then re-find the closest points; with the weights frozen the
    // matrix stays the same (one factorisation, then a pair of triangular solves a step)
    // and the frozen-weight energy falls monotonically. Outer: renew the weights (hole rims,
    // compatibility and confidence at the new closest points), which can move E either way
    // as vertices enter and leave the data term; keep the best state and stop after a
    // renewal that does not improve on it.
    report.stopped = "iteration limit";
    double best_energy = terms_of(X, data).total(stage.alpha, stage.beta, stage.gamma);
    Transforms best_X = X;
    std::vector<PointConstraint> best_data = data;
    Eigen::VectorXd best_w = weights;
    bool limit = false;
    mesh::Points positions = apply_transforms(level.source, X);  // of X, kept in step with it
    while (!limit) {
      const Eigen::VectorXd frozen = weights;
      double inner = terms_of(X, data).total(stage.alpha, stage.beta, stage.gamma);
      // Renew the weights at least every few steps: early on the surface moves far and
      // the vertices that should count change.
      constexpr int kFrozenSteps = 8;
      int steps = 0;
      bool settled = false;  // a step moved the vertices by less than min_step: the stage is done
      for (;;) {
        SolveTimes times;
        Transforms next = fast->solve(data, level.markers, stage.alpha, stage.beta, stage.gamma, &times, steps > 0);
        report.assembly_s += times.assembly_s;
        report.factorize_s += times.factorize_s;
        report.solve_s += times.solve_s;
        report.factorizations += times.factorizations;
        ++report.iterations;
        ++steps;
        if (stage.alpha == 0) {  // with no data term one solve is the minimum
          X = std::move(next);
          break;
        }
        mesh::Points next_positions = apply_transforms(level.source, next);
        std::vector<PointConstraint> next_data = frozen_data_at(next_positions, frozen);
        const double e = terms_of(next, next_data).total(stage.alpha, stage.beta, stage.gamma);
        // Falling by a fraction of E is not enough: with the data term near zero (vertices
        // on a noisy scan) E keeps falling by percents while nothing moves by a micrometre.
        const double step = (next_positions - positions).rowwise().norm().mean();
        positions.swap(next_positions);
        const bool moving = step >= o.min_step_m * kWorkScale;
        settled = !moving;
        const bool falling = e < inner * (1 - o.tolerance) && moving;
        X = std::move(next);
        data = std::move(next_data);
        inner = e;
        limit = report.iterations >= stage.max_iterations;
        if (limit || steps >= kFrozenSteps || !falling) break;
      }
      data = correspond(X, &weights);
      if (stage.alpha == 0) {
        report.stopped = "solved (no data term)";
        break;
      }
      const double energy = terms_of(X, data).total(stage.alpha, stage.beta, stage.gamma);
      const bool improved = energy < best_energy * (1 - o.tolerance);
      if (improved) {
        best_energy = energy;
        best_X = X;
        best_data = data;
        best_w = weights;
      }
      if (!improved || settled) {
        report.stopped = improved ? "settled" : "converged";
        break;
      }
    }
    if (stage.alpha != 0 && best_energy < terms_of(X, data).total(stage.alpha, stage.beta, stage.gamma)) {
      X = std::move(best_X);
      data = std::move(best_data);
      weights = std::move(best_w);
    }
  } else {
    // Closest points are re-found at every evaluation, as the paper did; the weights they
    // earn (rims, compatibility, confidence) are frozen for one L-BFGS-B run and renewed
    // between runs, since weights that jump from 0 to 1 inside a line search break it.
    report.stopped = "";
    for (int outer = 0; outer < 4; ++outer) {
      const Eigen::VectorXd frozen = weights;
      auto data_fn = [&](const Transforms& T) { return frozen_data(T, frozen); };
      const auto t0 = std::chrono::steady_clock::now();
      const LbfgsbResult r = minimise_lbfgsb(level.source, level.edges, data_fn, level.markers, stage.alpha, stage.beta,
                                             stage.gamma, X, 10 * stage.max_iterations, o.tolerance);
      report.solve_s += since(t0);
      report.iterations += r.iterations;
      report.stopped = std::to_string(r.evaluations) + " evaluations" + (r.stopped.empty() ? "" : "; " + r.stopped);
      X = r.X;
      data = correspond(X, &weights);
      if (stage.alpha == 0) break;
    }
    data = correspond(X, &weights);
  }
  // The flip guard at the stage's end: mask and solve again, a few rounds.
  if (guard_on) {
    constexpr int kGuardMargin = 3;
    for (int round = 0; round < o.flip_guard_rounds; ++round) {
      // Each round reaches two rings further: a flip inside an earlier mask is held by its
      // border, which has to move out.
      const int flipped = guard(X, data, o.flip_guard_rings + 2 * round);
      if (round == 0) report.flipped_before_guard = flipped;
      if (flipped == 0) break;
      // The masked vertices and a margin of their neighbours (with their data) are solved
      // again, the rest held: the exact minimiser over that region, for a small solve.
      std::vector<char> region = level.masked;
      grow_mask(level.adjacency, kGuardMargin, region);
      const auto t0 = std::chrono::steady_clock::now();
      solve_subset(level.source, level.edges, data, stage.alpha, level.markers, stage.beta, stage.gamma, region, X);
      report.solve_s += since(t0);
      data = correspond(X, &weights);
    }
    report.flipped = static_cast<int>(flipped_at(X).size());
  }
  report.terms = terms_of(X, data);
  report.energy = report.terms.total(stage.alpha, stage.beta, stage.gamma);
  report.seconds = since(t_stage);
}

}  // namespace

FitResult fit_template(const FitInput& in, const FitOptions& o, const std::function<void(const std::string&)>& on_progress) {
  const auto t_all = std::chrono::steady_clock::now();
  const ScopedBlasThreads one_blas_thread(1);  // see blas_threads.h
  const double kWorkScale = o.units_per_metre;
  if (!(kWorkScale > 0)) throw_usage("units_per_metre must be > 0");
  if (!in.template_positions || !in.template_triangles || !in.landmarks || !in.scan || !in.markers)
    throw_internal("fit_template: missing input");
  o.schedule.validate("schedule");
  if (!(o.max_distance_m > 0)) throw_usage("--max-distance must be > 0");
  const mesh::Mesh& scan_m = *in.scan;
  if (scan_m.triangle_count() == 0) throw_input("the scan has no triangles (a point cloud cannot be fitted; mesh it first)");
  scan_m.validate("the scan");
  const double scan_height = mesh::bounding_box(scan_m.positions).extent()(1);
  if (scan_height > 3.0)
    throw_input("the scan is " + std::to_string(scan_height) + " units tall: it looks like millimetres, but bodyspace works in metres");
  const double tmpl_height = mesh::bounding_box(*in.template_positions).extent()(1);
  if (tmpl_height > 3.0) throw_input("the template is " + std::to_string(tmpl_height) + " units tall: it looks like millimetres");

  // Markers by landmark name; unknown names are an error that lists them all.
  std::map<std::string, int> landmark_vertex;
  for (const auto& l : *in.landmarks) landmark_vertex[l.name] = l.vertex;
  std::vector<std::pair<int, Eigen::RowVector3d>> marker_pairs;  // template vertex, marker position (mm)
  std::string unknown;
  for (const auto& m : *in.markers) {
    const auto it = landmark_vertex.find(m.name);
    if (it == landmark_vertex.end()) unknown += (unknown.empty() ? "" : ", ") + m.name;
    else marker_pairs.emplace_back(it->second, kWorkScale * m.position.transpose());
  }
  if (!unknown.empty()) throw_input("markers without a landmark of that name: " + unknown);
  const bool use_markers = o.use_markers && !marker_pairs.empty();
  if (o.use_markers && marker_pairs.size() < 3)
    throw_input("at least 3 markers are needed for the initial alignment, got " + std::to_string(marker_pairs.size()) +
                " (use --no-markers to fit from a template that is already close)");

  const mesh::Points template_source = *in.template_positions * kWorkScale;
  const mesh::Triangles& tris = *in.template_triangles;
  const auto n = static_cast<int>(template_source.rows());
  mesh::Mesh scan_mm;
  scan_mm.positions = scan_m.positions * kWorkScale;
  scan_mm.triangles = scan_m.triangles;
  scan_mm.confidence = scan_m.confidence;
  const ScanTarget scan_high(scan_mm);

  // The template the transforms act on: warped through the markers, or as it is (then the
  // initial transforms are a similarity from the markers (Umeyama), or the identity).
  mesh::Points source = template_source;
  Eigen::Matrix4d similarity = Eigen::Matrix4d::Identity();
  bool warped = false;
  if (use_markers && o.marker_warp && marker_pairs.size() >= 4) {
    mesh::Points from(static_cast<Eigen::Index>(marker_pairs.size()), 3), to(from.rows(), 3);
    for (size_t k = 0; k < marker_pairs.size(); ++k) {
      from.row(static_cast<Eigen::Index>(k)) = template_source.row(marker_pairs[k].first);
      to.row(static_cast<Eigen::Index>(k)) = marker_pairs[k].second;
    }
    try {
      source = ThinPlateWarp(from, to, o.marker_warp_smoothing).apply(template_source);
      warped = true;
    } catch (const Error&) {
      // Markers in a plane (a handful on one side of a body) span no spline: fall back to
      // the similarity, which needs only three.
    }
  }
  if (use_markers && !warped) {
    Eigen::Matrix3Xd from(3, static_cast<Eigen::Index>(marker_pairs.size())), to(3, static_cast<Eigen::Index>(marker_pairs.size()));
    for (size_t k = 0; k < marker_pairs.size(); ++k) {
      from.col(static_cast<Eigen::Index>(k)) = source.row(marker_pairs[k].first).transpose();
      to.col(static_cast<Eigen::Index>(k)) = marker_pairs[k].second.transpose();
    }
    similarity = Eigen::umeyama(from, to, true);
  }
  auto initial = [&](int count) {
    Transforms X(4 * count, 3);
    for (int i = 0; i < count; ++i) {
      X.block<3, 3>(4 * i, 0) = similarity.topLeftCorner<3, 3>().transpose();
      X.row(4 * i + 3) = similarity.topRightCorner<3, 1>().transpose();
    }
    return X;
  };

  const Eigen::VectorXd region_fine = region_factors(template_source, tris, in.poor_region, o.region_taper_m * kWorkScale);
  FitResult result;
  result.markers_used = use_markers ? static_cast<int>(marker_pairs.size()) : 0;
  Transforms X_fine;
  bool have_fine = false;

  // Low resolution: a decimated template against a smoothed scan.
  const bool any_low = std::any_of(o.schedule.stages.begin(), o.schedule.stages.end(),
                                   [](const Stage& s) { return s.resolution == Resolution::low; });
  if (any_low) {
    const auto dec = mesh::decimate(source, tris, std::min(o.schedule.low_resolution_vertices, n));
    const mesh::Mesh scan_low_mesh = smoothed(scan_mm, o.schedule.scan_smoothing_iterations);
    const ScanTarget scan_low(scan_low_mesh);
    Level low;
    low.source = dec.positions;
    low.triangles = dec.triangles;
    low.edges = mesh::unique_edges(dec.triangles);
    low.scan = &scan_low;
    low.region.resize(dec.positions.rows());
    for (size_t c = 0; c < dec.coarse_to_fine.size(); ++c) low.region(static_cast<Eigen::Index>(c)) = region_fine(dec.coarse_to_fine[c]);
    const auto low_folds = fold_edges(low.source, low.region, o.fold_radius_m * kWorkScale, low.edges);
    low.edges.insert(low.edges.end(), low_folds.begin(), low_folds.end());
    if (use_markers)
      for (const auto& [v, m] : marker_pairs) {
        const mesh::SurfacePoint& sp = dec.fine_to_coarse[static_cast<size_t>(v)];
        PointConstraint c;
        c.count = 3;
        for (int k = 0; k < 3; ++k) {
          c.vertex[k] = dec.triangles(sp.triangle, k);
          c.coeff[k] = sp.barycentric(k);
        }
        // The landmark sits a little off the coarse surface; carry that offset along, so
        // that a template already on its markers needs no deformation at low resolution.
        Eigen::RowVector3d on_coarse = Eigen::RowVector3d::Zero();
        for (int k = 0; k < 3; ++k) on_coarse += c.coeff[k] * low.source.row(c.vertex[k]);
        const Eigen::RowVector3d offset = (source.row(v) - on_coarse) * similarity.topLeftCorner<3, 3>().transpose();
        c.target = m - offset;
        low.markers.push_back(c);
      }
    low.prepare();
    Transforms X = initial(static_cast<int>(dec.positions.rows()));
    QuadraticSolver solver(low.source, low.edges);
    Eigen::VectorXd w;
    for (const Stage& st : o.schedule.stages) {
      if (st.resolution != Resolution::low) continue;
      if (!use_markers && st.alpha == 0) continue;  // a markers-only stage means nothing without markers
      Stage s = st;
      if (!use_markers) s.gamma = 0;
      if (on_progress) on_progress("low resolution, alpha " + std::to_string(s.alpha));
      StageReport r;
      run_stage(low, s, o, X, &solver, r, w);
      result.stages.push_back(r);
    }
    // Upsample: each fine vertex takes the blend of its coarse triangle's transforms.
    X_fine.resize(4 * n, 3);
    for (int i = 0; i < n; ++i) {
      const mesh::SurfacePoint& sp = dec.fine_to_coarse[static_cast<size_t>(i)];
      Eigen::Matrix<double, 4, 3> T = Eigen::Matrix<double, 4, 3>::Zero();
      for (int k = 0; k < 3; ++k) T += sp.barycentric(k) * X.block<4, 3>(4 * dec.triangles(sp.triangle, k), 0);
      X_fine.block<4, 3>(4 * i, 0) = T;
    }
    have_fine = true;
  }
  if (!have_fine) X_fine = initial(n);

  // High resolution: the full template against the scan itself.
  Level high;
  high.source = source;
  high.triangles = tris;
  high.edges = mesh::unique_edges(tris);
  const auto high_folds = fold_edges(high.source, region_fine, o.fold_radius_m * kWorkScale, high.edges);
  high.edges.insert(high.edges.end(), high_folds.begin(), high_folds.end());
  high.scan = &scan_high;
  high.region = region_fine;
  high.prepare();
  if (use_markers)
    for (const auto& [v, m] : marker_pairs) {
      PointConstraint c;
      c.vertex[0] = v;
      c.target = m;
      high.markers.push_back(c);
    }
  std::unique_ptr<QuadraticSolver> solver;
  Eigen::VectorXd weights = Eigen::VectorXd::Zero(n);
  for (const Stage& st : o.schedule.stages) {
    if (st.resolution != Resolution::high) continue;
    if (!solver && o.solver == SolverKind::fast) solver = std::make_unique<QuadraticSolver>(high.source, high.edges);
    Stage s = st;
    if (!use_markers) s.gamma = 0;
    if (on_progress) on_progress("full resolution, alpha " + std::to_string(s.alpha));
    StageReport r;
    run_stage(high, s, o, X_fine, solver.get(), r, weights);
    result.stages.push_back(r);
  }
  if (weights.size() != n || std::none_of(o.schedule.stages.begin(), o.schedule.stages.end(),
                                          [](const Stage& s) { return s.resolution == Resolution::high; })) {
    // No high-resolution stage: report the weights the final transforms earn.
    CorrespondenceOptions co;
    co.max_distance = o.max_distance_m * kWorkScale;
    co.full_confidence = o.full_confidence;
    const mesh::Points p = apply_transforms(source, X_fine);
    data_constraints(scan_high, p, mesh::vertex_normals(p, tris), region_fine, co, &weights);
  }
  result.positions = apply_transforms(source, X_fine) / kWorkScale;
  result.data_weights = weights;
  result.seconds = since(t_all);
  return result;
}

}  // namespace bodyspace::fit
