#include "fit/registration.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <future>
#include <map>
#include <optional>

#include "common/blas_threads.h"
#include "common/errors.h"
#include "common/stopwatch.h"
#include "fit/correspondence.h"
#include "fit/fold_edges.h"
#include "fit/marker_warp.h"
#include "fit/poor_regions.h"
#include "fit/stage_runner.h"
#include "mesh/decimate.h"
#include "mesh/decimation_cache.h"
#include "mesh/geometry.h"
#include "mesh/topology.h"

namespace bodyspace::fit {
namespace {

// Vertices on the scan's hole rims, from the boundary edges its BVH already found.
std::vector<char> rim_vertices(const ScanTarget& scan, int vertex_count) {
  std::vector<char> rim(static_cast<size_t>(vertex_count), 0);
  const auto& mask = scan.bvh().boundary_mask();
  const mesh::Triangles& t = scan.triangles();
  for (Eigen::Index f = 0; f < t.rows(); ++f)
    if (const std::uint8_t m = mask[static_cast<size_t>(f)])
      for (int k = 0; k < 3; ++k)
        if (m >> k & 1u) rim[static_cast<size_t>(t(f, k))] = rim[static_cast<size_t>(t(f, (k + 1) % 3))] = 1;
  return rim;
}

// Taubin's lambda|mu smoothing (a shrink step, then an inflate step): smooths away noise and
// detail for the low-resolution fit without shrinking the limbs, as plain Laplacian smoothing
// would. Rims stay put.
mesh::Mesh smoothed(const mesh::Mesh& scan, const std::vector<char>& rim, int iterations) {
  mesh::Mesh out;
  out.positions = scan.positions;
  out.triangles = scan.triangles;
  out.confidence = scan.confidence;
  if (iterations <= 0) return out;
  const int n = scan.vertex_count();
  const mesh::Adjacency adj = mesh::vertex_adjacency(scan.triangles, n);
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

void finish_topology(LevelTopology& level, const mesh::Points& positions, double fold_radius, SolverKind solver) {
  level.edges = mesh::unique_edges(level.triangles);
  const auto folds = fold_edges(positions, level.region, fold_radius, level.edges);
  level.edges.insert(level.edges.end(), folds.begin(), folds.end());
  level.adjacency = mesh::vertex_adjacency(level.triangles, static_cast<int>(positions.rows()));
  if (solver == SolverKind::fast)
    level.solver = std::make_unique<QuadraticSolver>(static_cast<int>(positions.rows()), level.edges);
}

// Each marker's template vertex and position (working units).
using MarkerPairs = std::vector<std::pair<int, Eigen::RowVector3d>>;

// The start warped by a thin-plate spline through the markers into `source`; false (and
// `source` untouched) when the markers span no spline.
bool warp_through_markers(const mesh::Points& start_source, const MarkerPairs& pairs, double smoothing,
                          mesh::Points& source) {
  mesh::Points from(static_cast<Eigen::Index>(pairs.size()), 3), to(from.rows(), 3);
  for (size_t k = 0; k < pairs.size(); ++k) {
    from.row(static_cast<Eigen::Index>(k)) = start_source.row(pairs[k].first);
    to.row(static_cast<Eigen::Index>(k)) = pairs[k].second;
  }
  try {
    source = ThinPlateWarp(from, to, smoothing).apply(start_source);
    return true;
  } catch (const Error&) {
    // Markers in a plane (a handful on one side of a body) span no spline: fall back to
    // the similarity, which needs only three.
    return false;
  }
}

// The similarity (Umeyama, with scale) that takes the source's marker vertices onto the markers.
Eigen::Matrix4d marker_similarity(const mesh::Points& source, const MarkerPairs& pairs) {
  Eigen::Matrix3Xd from(3, static_cast<Eigen::Index>(pairs.size())), to(3, static_cast<Eigen::Index>(pairs.size()));
  for (size_t k = 0; k < pairs.size(); ++k) {
    from.col(static_cast<Eigen::Index>(k)) = source.row(pairs[k].first).transpose();
    to.col(static_cast<Eigen::Index>(k)) = pairs[k].second.transpose();
  }
  return Eigen::umeyama(from, to, true);
}

// `count` vertices' transforms, each the similarity: where the first stage starts.
Transforms initial_transforms(const Eigen::Matrix4d& similarity, int count) {
  Transforms X(4 * count, 3);
  for (int i = 0; i < count; ++i) {
    X.block<3, 3>(4 * i, 0) = similarity.topLeftCorner<3, 3>().transpose();
    X.row(4 * i + 3) = similarity.topRightCorner<3, 1>().transpose();
  }
  return X;
}

// The markers as points on the coarse template's triangles (where their fine vertices fall).
std::vector<PointTerm> coarse_marker_terms(const MarkerPairs& pairs, const mesh::DecimationResult& coarse,
                                           const mesh::Points& coarse_source, const mesh::Points& source,
                                           const Eigen::Matrix4d& similarity) {
  std::vector<PointTerm> terms;
  for (const auto& [v, m] : pairs) {
    const mesh::SurfacePoint& sp = coarse.fine_to_coarse[static_cast<size_t>(v)];
    PointTerm c;
    c.count = 3;
    for (int k = 0; k < 3; ++k) {
      c.vertex[k] = coarse.triangles(sp.triangle, k);
      c.coeff[k] = sp.barycentric(k);
    }
    // The landmark sits a little off the coarse surface; carry that offset along, so that
    // a template already on its markers needs no deformation at low resolution.
    Eigen::RowVector3d on_coarse = Eigen::RowVector3d::Zero();
    for (int k = 0; k < 3; ++k) on_coarse += c.coeff[k] * coarse_source.row(c.vertex[k]);
    const Eigen::RowVector3d offset = (source.row(v) - on_coarse) * similarity.topLeftCorner<3, 3>().transpose();
    c.target = m - offset;
    terms.push_back(c);
  }
  return terms;
}

// The markers as constraints on their template vertices.
std::vector<PointTerm> fine_marker_terms(const MarkerPairs& pairs) {
  std::vector<PointTerm> terms;
  for (const auto& [v, m] : pairs) {
    PointTerm c;
    c.vertex[0] = v;
    c.target = m;
    terms.push_back(c);
  }
  return terms;
}

// Upsampling: each of the `n` fine vertices takes the blend of its coarse triangle's transforms.
Transforms upsampled_transforms(const Transforms& X, const mesh::DecimationResult& coarse, int n) {
  Transforms fine(4 * n, 3);
  for (int i = 0; i < n; ++i) {
    const mesh::SurfacePoint& sp = coarse.fine_to_coarse[static_cast<size_t>(i)];
    Eigen::Matrix<double, 4, 3> T = Eigen::Matrix<double, 4, 3>::Zero();
    for (int k = 0; k < 3; ++k) T += sp.barycentric(k) * X.block<4, 3>(4 * coarse.triangles(sp.triangle, k), 0);
    fine.block<4, 3>(4 * i, 0) = T;
  }
  return fine;
}

}  // namespace

struct Registration::Impl {
  RegistrationTemplate tmpl;
  FitOptions options;
  double scale = 1000;           // working units per metre
  mesh::Points template_source;  // working units
  bool any_low = false;
  LevelTopology high, low;
  mesh::DecimationResult coarse;  // the low resolution: the template decimated once
  double preparation_s = 0;

  FitSummary run(const FitRequest& request, const FitControl& control);

 private:
  // One fit's scan, markers and source, as run() prepares them for both levels.
  struct FitPlan {
    const mesh::Mesh* scan = nullptr;       // metres
    const ScanTarget* scan_high = nullptr;  // the scan itself, prepared for closest points
    MarkerPairs marker_pairs;
    bool use_markers = false;
    mesh::Points source;  // working units
    Eigen::Matrix4d similarity = Eigen::Matrix4d::Identity();
    double poor_region_floor = 0;
  };

  int vertex_count() const { return static_cast<int>(template_source.rows()); }
  // The markers on template vertices. \throw Error(input) for fewer than three when markers are used.
  MarkerPairs marker_pairs_of(const std::vector<scan::Marker>& markers) const;
  void place_source(const mesh::Points& start, FitPlan& plan) const;
  void run_stages(LevelState& level, Resolution resolution, bool use_markers, const FitControl& control, Transforms& X,
                  Eigen::VectorXd& weights, FitSummary& result) const;
  Transforms fit_low(const FitPlan& plan, const FitControl& control, FitSummary& result) const;
  Eigen::VectorXd fit_high(const FitPlan& plan, const FitControl& control, Transforms& X, FitSummary& result) const;
};

Registration::Registration(RegistrationTemplate tmpl, const FitOptions& options) : impl_(std::make_unique<Impl>()) {
  const auto t0 = now();
  options.validate();
  Impl& s = *impl_;
  s.options = options;
  s.scale = options.units_per_metre;
  if (tmpl.triangles.rows() == 0 || tmpl.positions.rows() == 0) throw_input("the template has no triangles");
  const double tmpl_height = mesh::bounding_box(tmpl.positions).extent()(1);
  if (tmpl_height > 3.0)
    throw_input("the template is " + std::to_string(tmpl_height) + " units tall: it looks like millimetres");
  s.tmpl = std::move(tmpl);
  s.template_source = s.tmpl.positions * s.scale;
  const auto n = static_cast<int>(s.template_source.rows());

  s.high.triangles = s.tmpl.triangles;
  s.high.region = template_region_factors(s.tmpl, options);

  s.any_low = std::any_of(options.schedule.stages.begin(), options.schedule.stages.end(),
                          [](const Stage& st) { return st.resolution == Resolution::low; });
  // The two resolutions are prepared side by side (the decimation is most of the wait: 0.33 of
  // 0.45 s on one core, measured).
  std::future<void> low;
  if (s.any_low)
    low = std::async(std::launch::async, [&s, &options, n] {
      // The coarse template comes from the template itself, not from each fit's warped copy,
      // so that its topology (and so the solver's analysis) is the same for every fit; the
      // decimation keeps vertex positions, so a fit's coarse source is a subset of its rows.
      s.coarse = mesh::cached_decimate(s.template_source, s.tmpl.triangles, std::min(options.schedule.low_resolution_vertices, n),
                                       options.cache_folder);
      s.low.triangles = s.coarse.triangles;
      s.low.region.resize(s.coarse.positions.rows());
      for (size_t c = 0; c < s.coarse.coarse_to_fine.size(); ++c)
        s.low.region(static_cast<Eigen::Index>(c)) = s.high.region(s.coarse.coarse_to_fine[c]);
      finish_topology(s.low, s.coarse.positions, options.fold_radius_m * s.scale, options.solver);
    });
  finish_topology(s.high, s.template_source, options.fold_radius_m * s.scale, options.solver);
  if (low.valid()) low.get();  // rethrows what the coarse side threw
  s.preparation_s = seconds_since(t0);
}

Eigen::VectorXd template_region_factors(const RegistrationTemplate& tmpl, const FitOptions& options) {
  const double scale = options.units_per_metre;
  return region_factors(tmpl.positions * scale, tmpl.triangles, tmpl.poor_region, options.region_taper_m * scale);
}

Registration::~Registration() = default;
Registration::Registration(Registration&&) noexcept = default;
Registration& Registration::operator=(Registration&&) noexcept = default;

const FitOptions& Registration::options() const { return impl_->options; }
const RegistrationTemplate& Registration::registration_template() const { return impl_->tmpl; }
double Registration::preparation_seconds() const { return impl_->preparation_s; }
const Eigen::VectorXd& Registration::poor_region_factors() const { return impl_->high.region; }

FitSummary Registration::fit(const mesh::Mesh& scan, const std::vector<scan::Marker>& markers,
                             const FitControl& control) {
  FitRequest request;
  request.scan = &scan;
  request.markers = &markers;
  return impl_->run(request, control);
}

FitSummary Registration::fit(const FitRequest& request, const FitControl& control) { return impl_->run(request, control); }

FitSummary Registration::Impl::run(const FitRequest& rq, const FitControl& control) {
  const auto t_all = now();
  if (!rq.scan) throw_internal("Registration::fit: no scan");
  static const std::vector<scan::Marker> no_markers;
  const std::vector<scan::Marker>& markers = rq.markers ? *rq.markers : no_markers;
  const mesh::Points& start = rq.start ? *rq.start : tmpl.positions;
  if (start.rows() != tmpl.positions.rows())
    throw_usage("the start body has " + std::to_string(start.rows()) + " vertices, the template " +
                std::to_string(tmpl.positions.rows()));
  const ScopedBlasThreads one_blas_thread(1);  // see blas_threads.h
  ScanTarget::require_fittable(*rq.scan);
  ScanTarget::require_in_metres(*rq.scan);

  FitPlan plan;
  plan.scan = rq.scan;
  plan.poor_region_floor = rq.poor_region_floor;
  plan.marker_pairs = marker_pairs_of(markers);  // unknown names first: the more telling error
  if (options.use_markers) scan::require_markers_on_scan(rq.scan->positions, markers);
  plan.use_markers = options.use_markers && !plan.marker_pairs.empty();

  FitSummary result;
  result.solver = options.solver;
  // The scan stays in metres (its target may be the caller's, shared with other fits of it);
  // the levels query it at their working scale.
  const auto t_scan = now();
  std::optional<ScanTarget> own_target;
  plan.scan_high = rq.target ? rq.target : &own_target.emplace(*rq.scan);
  if (plan.scan_high->triangles().rows() != rq.scan->triangles.rows())
    throw_internal("Registration::fit: the scan target is of another scan");
  result.scan_preparation_s += seconds_since(t_scan);

  place_source(start, plan);
  result.markers_used = plan.use_markers ? static_cast<int>(plan.marker_pairs.size()) : 0;
  Transforms X_fine = any_low ? fit_low(plan, control, result) : initial_transforms(plan.similarity, vertex_count());
  const Eigen::VectorXd weights = fit_high(plan, control, X_fine, result);
  result.positions = apply_transforms(plan.source, X_fine) / scale;
  result.data_weights = weights;
  result.seconds = seconds_since(t_all);
  return result;
}

MarkerPairs Registration::Impl::marker_pairs_of(const std::vector<scan::Marker>& markers) const {
  MarkerPairs pairs;
  for (const scan::ResolvedMarker& m : scan::resolve_markers(tmpl.landmarks, markers, tmpl.name))
    pairs.emplace_back(m.vertex, scale * m.position.transpose());
  if (options.use_markers && pairs.size() < 3)
    throw_input("at least 3 markers are needed for the initial alignment, got " + std::to_string(pairs.size()) +
                " (a fit without markers must start from a template that is already close)");
  return pairs;
}

// The source the transforms act on: the start warped through the markers, or as it is
// (then the initial transforms are a similarity from the markers (Umeyama), or the identity).
void Registration::Impl::place_source(const mesh::Points& start, FitPlan& plan) const {
  const mesh::Points start_source = start * scale;
  plan.source = start_source;
  bool warped = false;
  if (plan.use_markers && options.marker_warp && plan.marker_pairs.size() >= 4)
    warped = warp_through_markers(start_source, plan.marker_pairs, options.marker_warp_smoothing, plan.source);
  if (plan.use_markers && !warped) plan.similarity = marker_similarity(plan.source, plan.marker_pairs);
}

// Runs the schedule's stages of one resolution on `level`, until one is cancelled.
void Registration::Impl::run_stages(LevelState& level, Resolution resolution, bool use_markers,
                                    const FitControl& control, Transforms& X, Eigen::VectorXd& weights,
                                    FitSummary& result) const {
  for (const Stage& st : options.schedule.stages) {
    if (st.resolution != resolution || result.termination == Termination::cancelled) continue;
    if (!use_markers && st.alpha == 0) continue;  // a markers-only stage means nothing without markers
    Stage s = st;
    if (!use_markers) s.gamma = 0;
    if (control.on_progress)
      control.on_progress(std::string(resolution == Resolution::low ? "low" : "full") + " resolution, alpha " +
                          std::to_string(s.alpha));
    result.stages.push_back(StageRunner(level, s, options, control.cancelled).run(X, weights));
    result.termination = result.stages.back().termination;
  }
}

// Low resolution: the coarse template against a smoothed scan. Returns its transforms
// upsampled to the full template, where the high resolution starts.
Transforms Registration::Impl::fit_low(const FitPlan& plan, const FitControl& control, FitSummary& result) const {
  const auto t_low_scan = now();
  const mesh::Mesh scan_low_mesh = smoothed(*plan.scan, rim_vertices(*plan.scan_high, plan.scan->vertex_count()),
                                            options.schedule.scan_smoothing_iterations);
  const ScanTarget scan_low(scan_low_mesh, *plan.scan_high);
  result.scan_preparation_s += seconds_since(t_low_scan);
  LevelState level;
  level.topology = &low;
  level.scan = &scan_low;
  level.scan_scale = scale;
  level.region = poor_region_weights(low.region, plan.poor_region_floor);
  const auto nc = static_cast<Eigen::Index>(coarse.coarse_to_fine.size());
  level.source.resize(nc, 3);
  for (Eigen::Index c = 0; c < nc; ++c)
    level.source.row(c) = plan.source.row(coarse.coarse_to_fine[static_cast<size_t>(c)]);
  if (plan.use_markers)
    level.markers = coarse_marker_terms(plan.marker_pairs, coarse, level.source, plan.source, plan.similarity);
  level.begin();
  Transforms X = initial_transforms(plan.similarity, static_cast<int>(nc));
  Eigen::VectorXd w;
  run_stages(level, Resolution::low, plan.use_markers, control, X, w, result);
  return upsampled_transforms(X, coarse, vertex_count());
}

// High resolution: the full template against the scan itself, from `X` (updated). Returns the
// data weights of the last stage.
Eigen::VectorXd Registration::Impl::fit_high(const FitPlan& plan, const FitControl& control, Transforms& X,
                                             FitSummary& result) const {
  LevelState level;
  level.topology = &high;
  level.scan = plan.scan_high;
  level.scan_scale = scale;
  level.region = poor_region_weights(high.region, plan.poor_region_floor);
  level.source = plan.source;
  if (plan.use_markers) level.markers = fine_marker_terms(plan.marker_pairs);
  level.begin();
  Eigen::VectorXd weights = Eigen::VectorXd::Zero(vertex_count());
  run_stages(level, Resolution::high, plan.use_markers, control, X, weights, result);
  const bool any_high = std::any_of(options.schedule.stages.begin(), options.schedule.stages.end(),
                                    [](const Stage& st) { return st.resolution == Resolution::high; });
  if (!any_high || result.termination == Termination::cancelled) {
    // No high-resolution stage ran: report the weights the final transforms earn.
    CorrespondenceOptions co;
    co.max_distance = options.max_distance_m * scale;
    co.full_confidence = options.full_confidence;
    co.threads = options.threads;
    co.scale = scale;
    const mesh::Points p = apply_transforms(plan.source, X);
    data_constraints(*plan.scan_high, p, mesh::vertex_normals(p, high.triangles), level.region, co, &weights);
  }
  return weights;
}

}  // namespace bodyspace::fit
