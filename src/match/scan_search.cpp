#include "match/scan_search.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <optional>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "common/errors.h"
#include "common/parallel.h"
#include "common/stopwatch.h"
#include "fit/correspondence.h"
#include "fit/poor_regions.h"
#include "match/sampling.h"
#include "mesh/geometry.h"
#include "mesh/topology.h"
#include "spatial/triangle_bvh.h"

namespace bodyspace::match {

namespace {
constexpr double kMinBodyHeight = 0.8, kMaxBodyHeight = 2.5;
constexpr int kMinBodyVertices = 1000;
constexpr double kTangential = 0.1;         // a surface term's tangential pull against its normal one

Eigen::Matrix3d yaw_rotation(double yaw) { return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()).toRotationMatrix(); }

struct Round {
  int components;       // free shape weights (0: all)
  double max_distance;  // metres
  int iterations;
  double pose_sigma;    // radians
};
}  // namespace

void MatchOptions::validate() const {
  for (const auto& [name, sigma] : {std::pair<const char*, double>{"the markers' noise", marker_sigma_m}, {"the scan's noise", data_sigma_m}})
    if (!std::isfinite(sigma) || sigma < 1e-4 || sigma > 1.0) {  // isfinite first: a NaN compared raises FE_INVALID
      char buf[160];
      std::snprintf(buf, sizeof buf, "%s (sigma) must be between 0.1 and 1000 mm, got %g mm", name, 1000 * sigma);
      throw_usage(buf);
    }
}

double BodyMatch::pose_max_deg() const {
  double m = 0;
  for (Eigen::Index i = ParameterLayout::kPose; i + 3 <= parameters.x.size() - shape_components; i += 3)
    m = std::max(m, parameters.x.segment<3>(i).norm());
  return m * 180 / M_PI;
}

ScanFrame scan_frame(const mesh::Mesh& scan) {
  fit::ScanTarget::require_fittable(scan);
  int pieces = 0;
  const std::vector<int> piece = mesh::vertex_components(scan.triangles, scan.vertex_count(), &pieces);
  std::vector<int> size(static_cast<size_t>(pieces), 0);
  for (int c : piece) ++size[static_cast<size_t>(c)];
  const int largest = static_cast<int>(std::max_element(size.begin(), size.end()) - size.begin());
  ScanFrame f;
  f.piece_vertices = size[static_cast<size_t>(largest)];
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int v = 0; v < scan.vertex_count(); ++v)
    if (piece[static_cast<size_t>(v)] == largest) lo = std::min(lo, scan.positions(v, 1)), hi = std::max(hi, scan.positions(v, 1));
  f.floor_y = lo;
  f.height_m = hi - lo;
  if (f.piece_vertices < kMinBodyVertices || f.height_m < kMinBodyHeight || f.height_m > kMaxBodyHeight) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.2f", f.height_m);
    throw_input("the scan has no body-sized piece: its largest connected piece is " + std::string(buf) + " m tall with " +
                std::to_string(f.piece_vertices) + " vertices (a standing person: 0.8 to 2.5 m, Y up, metres, at least " +
                std::to_string(kMinBodyVertices) + " vertices)");
  }
  // Area-weighted centre and horizontal covariance of the piece.
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  double total = 0;
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (Eigen::Index t = 0; t < scan.triangles.rows(); ++t) {
    if (piece[static_cast<size_t>(scan.triangles(t, 0))] != largest) continue;
    const Eigen::Vector3d a = scan.positions.row(scan.triangles(t, 0)), b = scan.positions.row(scan.triangles(t, 1)),
                          d = scan.positions.row(scan.triangles(t, 2));
    const double area = 0.5 * (b - a).cross(d - a).norm();
    const Eigen::Vector3d m = (a + b + d) / 3;
    c += area * m;
    total += area;
    const Eigen::Vector2d h(m.x(), m.z());
    cov += area * h * h.transpose();
  }
  if (!(total > 0)) throw_input("the scan's largest piece has no area");
  c /= total;
  cov = cov / total - Eigen::Vector2d(c.x(), c.z()) * Eigen::Vector2d(c.x(), c.z()).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  const Eigen::Vector2d major = eig.eigenvectors().col(1);
  f.centre = c;
  f.lateral = Eigen::Vector3d(major.x(), 0, major.y()).normalized();
  return f;
}

namespace {
class Matcher {
 public:
  // `triangles` is the body's, `scan` and `target` the scan's (all null for a fit to markers
  // alone, which needs only the body).
  Matcher(const ArticulatedBody& body, const mesh::Triangles* triangles, const mesh::Mesh* scan, const fit::ScanTarget* target,
          const MatchOptions& o)
      : body_(body), triangles_(triangles), o_(o) {
    if (o.region_factor.size() == body.vertex_count())
      region_ = fit::poor_region_weights(o.region_factor, fit::kPoorRegionFloorSearch);
    else if (o.region_factor.size() == 0)
      region_.setOnes(body.vertex_count());
    else
      throw_internal("match: region factors for " + std::to_string(o.region_factor.size()) + " vertices, the body has " +
                     std::to_string(body.vertex_count()));
    if (!scan) return;
    if (!triangles || !target) throw_internal("match: a scan without the body's triangles or its target");
    const mesh::Points mean = body.rest_body(Eigen::VectorXd::Zero(body.layout().components));
    Eigen::VectorXd weight = vertex_areas(mean, *triangles).cwiseProduct(region_);
    const int wrists[2] = {body.rig().joint_index("wrist.L"), body.rig().joint_index("wrist.R")};
    const std::vector<int> part = body::dominant_joints(body.rig());
    for (int v = 0; v < body.vertex_count(); ++v)
      if (part[static_cast<size_t>(v)] == wrists[0] || part[static_cast<size_t>(v)] == wrists[1]) weight(v) *= o.hand_sample_boost;
    model_samples_ = weighted_samples(weight, o.model_samples, o.seed);
    scan_ = scan;
    target_ = target;
    scan_normals_ = mesh::vertex_normals(scan->positions, scan->triangles);
    scan_samples_ = weighted_samples(vertex_areas(scan->positions, scan->triangles), o.scan_samples, o.seed + 1);
  }

  // Once cancelled, every later round returns at once: the parameters stay where they were.
  bool cancelled() const { return cancelled_; }

  // One round: correspondences at p, then the solver from p, on `threads` cores (0: the
  // options'). Rounds of different hypotheses may run at once.
  void round(BodyParameters& p, const Round& r, const MarkerTargets& markers, int threads = 0) {
    if (cancelled_ || (o_.cancelled && o_.cancelled())) {
      cancelled_ = true;
      return;
    }
    const int workers = threads > 0 ? threads : o_.threads;
    std::vector<TermGroup> groups;
    if (scan_) {
      ArticulatedBody::State s;
      body_.set(p, s);
      const mesh::Points posed = body_.positions(s);
      groups.push_back(model_to_scan(posed, r.max_distance, workers));
      groups.push_back(scan_to_model(posed, r.max_distance, workers));
    }
    if (!markers.vertices.empty()) groups.push_back(marker_group(markers));
    SolveOptions so;
    so.max_iterations = r.iterations;
    so.pose_sigma_rad = r.pose_sigma;
    so.free_components = r.components <= 0 ? -1 : r.components;
    so.threads = parallel_workers(1 << 20, workers);
    so.cancelled = o_.cancelled;
    if (solve_body(body_, p, groups, so).termination == fit::Termination::cancelled) cancelled_ = true;
  }

  // How well p fits the scan, in both directions (metres; distances capped, so that a missing
  // limb costs the cap, not more): the hypotheses are compared by it.
  double score(const BodyParameters& p, double cap = 0.05) const {
    ArticulatedBody::State s;
    body_.set(p, s);
    const mesh::Points posed = body_.positions(s);
    const mesh::Points normals = mesh::vertex_normals(posed, *triangles_);
    double sum = 0;
    for (int v : model_samples_) {
      const auto cp = target_->bvh().closest_point(posed.row(v).transpose(), cap);
      const bool ok = cp.found() && fit::compatible_normals(normals.row(v), target_->face_normals().row(cp.triangle), fit::kSearchNormalsCos);
      sum += ok ? cp.distance : cap;
    }
    const spatial::TriangleBvh model(posed, *triangles_);
    const mesh::Points faces = mesh::face_normals(posed, *triangles_);
    double back = 0;
    for (int q : scan_samples_) {
      const auto cp = model.closest_point(scan_->positions.row(q).transpose(), cap);
      const bool ok = cp.found() && fit::compatible_normals(faces.row(cp.triangle), scan_normals_.row(q), fit::kSearchNormalsCos);
      back += ok ? cp.distance : cap;
    }
    return sum / static_cast<double>(std::max<size_t>(1, model_samples_.size())) +
           back / static_cast<double>(std::max<size_t>(1, scan_samples_.size()));
  }

  double scan_distance(const mesh::Points& posed) const {
    double sum = 0;
    int n = 0;
    for (int v = 0; v < posed.rows(); ++v) {
      const auto cp = target_->bvh().closest_point(posed.row(v).transpose(), 0.03);
      if (cp.found() && !cp.on_boundary) sum += cp.distance, ++n;
    }
    return n ? sum / n : 0.03;
  }

 private:
  TermGroup model_to_scan(const mesh::Points& posed, double max_distance, int threads) const {
    const mesh::Points normals = mesh::vertex_normals(posed, *triangles_);
    std::vector<std::optional<PointTerm>> found(model_samples_.size());
    parallel_for(static_cast<std::int64_t>(model_samples_.size()), threads, [&](std::int64_t i, int) {
      const int v = model_samples_[static_cast<size_t>(i)];
      const auto cp = target_->bvh().closest_point(posed.row(v).transpose(), max_distance);
      if (!cp.found() || cp.on_boundary) return;  // nothing near, or a hole's rim: filled from the model
      const Eigen::Vector3d n = target_->face_normals().row(cp.triangle).transpose();
      if (!fit::compatible_normals(normals.row(v), n.transpose(), fit::kSearchNormalsCos) || region_(v) == 0) return;
      const double w = 1.0;
      found[static_cast<size_t>(i)] = surface_term(&v, &w, 1, cp.point, n, o_.data_sigma_m / region_(v), kTangential);
    }, 64);
    return surface_group(found);
  }

  // The terms found, under the scan's robust loss (Huber at one sigma).
  static TermGroup surface_group(const std::vector<std::optional<PointTerm>>& found) {
    TermGroup g;
    g.loss = Loss::huber;
    g.loss_scale = 1;
    for (const auto& t : found)
      if (t) g.terms.push_back(*t);
    return g;
  }

  TermGroup scan_to_model(const mesh::Points& posed, double max_distance, int threads) const {
    const spatial::TriangleBvh model(posed, *triangles_);
    const mesh::Points faces = mesh::face_normals(posed, *triangles_);
    std::vector<std::optional<PointTerm>> found(scan_samples_.size());
    parallel_for(static_cast<std::int64_t>(scan_samples_.size()), threads, [&](std::int64_t i, int) {
      const int q = scan_samples_[static_cast<size_t>(i)];
      const Eigen::Vector3d point = scan_->positions.row(q).transpose();
      const auto cp = model.closest_point(point, max_distance);
      // A bridge (scan surface spanning two limbs) or the far side of a thin part: the normals disagree.
      if (!cp.found() || !fit::compatible_normals(faces.row(cp.triangle), scan_normals_.row(q), fit::kSearchNormalsCos)) return;
      const mesh::Triangles& tri = *triangles_;
      const int vs[3] = {tri(cp.triangle, 0), tri(cp.triangle, 1), tri(cp.triangle, 2)};
      const double ws[3] = {cp.barycentric(0), cp.barycentric(1), cp.barycentric(2)};
      const double region = (region_(vs[0]) + region_(vs[1]) + region_(vs[2])) / 3;
      if (region == 0) return;
      found[static_cast<size_t>(i)] = surface_term(vs, ws, 3, point, scan_normals_.row(q).transpose(), o_.data_sigma_m / region, kTangential);
    }, 64);
    return surface_group(found);
  }

  TermGroup marker_group(const MarkerTargets& m) const {
    TermGroup g;
    g.loss = Loss::cauchy;
    g.loss_scale = 3;  // a marker 3 sigma (15 mm) off starts to count less: a wrong marker cannot drag the body
    for (size_t i = 0; i < m.vertices.size(); ++i) g.terms.push_back(marker_term(m.vertices[i], m.positions[i], o_.marker_sigma_m));
    return g;
  }

  const ArticulatedBody& body_;
  const mesh::Triangles* triangles_;  // null for a fit to markers alone
  const MatchOptions& o_;
  Eigen::VectorXd region_;
  std::vector<int> model_samples_, scan_samples_;
  const mesh::Mesh* scan_ = nullptr;
  const fit::ScanTarget* target_ = nullptr;
  mesh::Points scan_normals_;
  std::atomic<bool> cancelled_ = false;
};

BodyMatch finish(const ArticulatedBody& body, const BodyParameters& p, const Matcher* matcher, bool cancelled, SteadyTime t0) {
  BodyMatch m;
  m.termination = cancelled ? fit::Termination::cancelled : fit::Termination::converged;
  m.parameters = p;
  m.shape_components = body.layout().components;
  ArticulatedBody::State s;
  body.set(p, s);
  m.positions = body.positions(s);
  if (matcher) m.scan_distance_m = matcher->scan_distance(m.positions);
  m.seconds = seconds_since(t0);
  return m;
}

const std::vector<Round>& fine_rounds() {
  static const std::vector<Round> r = {{15, 0.08, 8, 0.35}, {0, 0.05, 8, 0.35}, {0, 0.03, 10, 0.35}, {0, 0.02, 10, 0.35}};
  return r;
}
}  // namespace

BodyMatch match_markers(const ArticulatedBody& body, const MarkerTargets& markers, const MatchOptions& o) {
  const SteadyTime t0 = now();
  o.validate();
  if (markers.vertices.size() != markers.positions.size()) throw_internal("match_markers: sizes differ");
  if (markers.vertices.size() < 3)
    throw_usage("a marker-only fit needs at least 3 markers, got " + std::to_string(markers.vertices.size()));
  for (int v : markers.vertices)
    if (v < 0 || v >= body.vertex_count())
      throw_usage("marker vertex " + std::to_string(v) + " lies outside the template's " + std::to_string(body.vertex_count()));
  const auto n = static_cast<Eigen::Index>(markers.vertices.size());
  const mesh::Points mean = body.rest_body(Eigen::VectorXd::Zero(body.layout().components));
  mesh::Points from(n, 3), to(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    from.row(i) = mean.row(markers.vertices[static_cast<size_t>(i)]);
    to.row(i) = markers.positions[static_cast<size_t>(i)].transpose();
  }
  BodyParameters p = body.rest_parameters();
  const Eigen::Matrix4d motion = Eigen::umeyama(from.transpose(), to.transpose(), false);  // rigid, no scale
  p.base_rotation = motion.topLeftCorner<3, 3>();
  p.x.segment<3>(ParameterLayout::kTranslation) = motion.topRightCorner<3, 1>();
  Matcher m(body, nullptr, nullptr, nullptr, o);
  m.round(p, {0, 0, 10, 0.1}, markers);   // placement and the gross shape, pose held near rest
  m.round(p, {0, 0, 30, 0.35}, markers);  // then the pose
  return finish(body, p, nullptr, m.cancelled(), t0);
}

BodyMatch match_scan(const ArticulatedBody& body, const mesh::Triangles& triangles, const mesh::Mesh& scan,
                     const fit::ScanTarget& target, const MarkerTargets& markers, const MatchOptions& o) {
  const SteadyTime t0 = now();
  o.validate();
  const ScanFrame frame = scan_frame(scan);
  if (target.triangles().rows() != scan.triangles.rows()) throw_internal("match_scan: the scan target is of another scan");
  Matcher m(body, &triangles, &scan, &target, o);
  if (!markers.vertices.empty()) {
    // With markers, they place the body; the scan then refines it.
    const BodyMatch placed = match_markers(body, markers, o);
    BodyParameters p = placed.parameters;
    if (placed.termination == fit::Termination::cancelled) return finish(body, p, &m, true, t0);
    for (const Round& r : fine_rounds()) m.round(p, r, markers);
    return finish(body, p, &m, m.cancelled(), t0);
  }
  // Hypotheses: the model's lateral axis (X) along the scan's, either way, and across it.
  const double along = std::atan2(-frame.lateral.z(), frame.lateral.x());
  std::vector<double> yaws = {along, along + M_PI, along + M_PI / 2, along - M_PI / 2};
  yaws.resize(static_cast<size_t>(std::clamp(o.yaw_hypotheses, 1, 4)));
  const mesh::Points mean = body.rest_body(Eigen::VectorXd::Zero(body.layout().components));
  const Eigen::Vector3d mean_centre = mean.colwise().mean().transpose();
  static const std::vector<Round> coarse = {{4, 0.30, 6, 0.1}, {4, 0.15, 6, 0.2}, {8, 0.10, 6, 0.3}};
  // The hypotheses are independent: each on a core of its own (one solve on two cores spends
  // much of its time handing work over).
  std::vector<BodyParameters> starts(yaws.size());
  std::vector<double> scores(yaws.size());
  parallel_for(static_cast<std::int64_t>(yaws.size()), o.threads, [&](std::int64_t h, int) {
    BodyParameters& p = starts[static_cast<size_t>(h)];
    p = body.rest_parameters();
    p.base_rotation = yaw_rotation(yaws[static_cast<size_t>(h)]);
    const mesh::Points turned = mean * p.base_rotation.transpose();
    Eigen::Vector3d t = frame.centre - p.base_rotation * mean_centre;
    t.y() = frame.floor_y - turned.col(1).minCoeff();
    p.x.segment<3>(ParameterLayout::kTranslation) = t;
    for (const Round& r : coarse) m.round(p, r, markers, 1);
    scores[static_cast<size_t>(h)] = m.score(p);
  });
  if (m.cancelled()) return finish(body, starts.front(), &m, true, t0);
  // The two best hypotheses go on to the fine rounds (a coarse fit can rank a good start
  // second when an arm has not found its place yet); the better fit at the end wins.
  std::vector<size_t> order(starts.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return scores[a] < scores[b]; });
  const size_t finalists = std::min<size_t>(2, order.size());
  std::vector<BodyParameters> fine(finalists);
  std::vector<double> fine_scores(finalists);
  parallel_for(static_cast<std::int64_t>(finalists), o.threads, [&](std::int64_t r, int) {
    BodyParameters& p = fine[static_cast<size_t>(r)];
    p = starts[order[static_cast<size_t>(r)]];
    for (const Round& f : fine_rounds()) m.round(p, f, markers, 1);
    fine_scores[static_cast<size_t>(r)] = m.score(p, 0.02);
  });
  if (m.cancelled()) return finish(body, fine.front(), &m, true, t0);
  BodyParameters chosen;
  double chosen_score = std::numeric_limits<double>::infinity();
  double chosen_yaw = 0;
  for (size_t r = 0; r < finalists; ++r)
    if (fine_scores[r] < chosen_score) chosen_score = fine_scores[r], chosen = fine[r], chosen_yaw = yaws[order[r]] * 180 / M_PI;
  BodyMatch out = finish(body, chosen, &m, false, t0);
  out.yaw_deg = chosen_yaw;
  out.hypothesis_scores = scores;
  return out;
}

}  // namespace bodyspace::match
