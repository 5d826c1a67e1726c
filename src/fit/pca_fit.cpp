#include "fit/pca_fit.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include "common/errors.h"
#include "fit/registration.h"
#include "mesh/geometry.h"

namespace bodyspace::fit {
namespace {
void check(const PcaModelView& m) {
  if (!m.mean || !m.components || !m.variances || m.components->rows() != m.mean->size() ||
      m.variances->size() != m.components->cols() || m.mean->size() % 3 != 0)
    throw_internal("PCA fit: inconsistent model");
}

mesh::Points model_body(const PcaModelView& m, const Eigen::VectorXd& w) {
  const Eigen::VectorXd x = *m.mean + *m.components * w;
  return Eigen::Map<const mesh::Points>(x.data(), x.size() / 3, 3);
}

// Weighted rigid motion (no scale) taking rows of `from` onto rows of `to`.
void rigid(const mesh::Points& from, const mesh::Points& to, const Eigen::VectorXd& w, Eigen::Matrix3d& R, Eigen::Vector3d& t) {
  const double sw = w.sum();
  if (!(sw > 0)) return;
  const Eigen::RowVector3d cf = (w.asDiagonal() * from).colwise().sum() / sw, ct = (w.asDiagonal() * to).colwise().sum() / sw;
  const Eigen::Matrix3d H = (from.rowwise() - cf).transpose() * w.asDiagonal() * (to.rowwise() - ct);
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if ((svd.matrixV() * svd.matrixU().transpose()).determinant() < 0) D(2, 2) = -1;
  R = svd.matrixV() * D * svd.matrixU().transpose();
  t = ct.transpose() - R * cf.transpose();
}

// argmin_p sum_i w_i ||mu_i + U_i p - y_i||^2 / s^2 + sum_j p_j^2 / var_j over the first k
// components, for the vertices `rows` (targets y in the model's frame).
Eigen::VectorXd solve_weights(const PcaModelView& m, const std::vector<int>& rows, const mesh::Points& y, const Eigen::VectorXd& w,
                              double sigma, int k) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(k, k);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(k);
  const auto& U = *m.components;
  const auto& mu = *m.mean;
  const double inv_s2 = 1.0 / (sigma * sigma);
  for (size_t r = 0; r < rows.size(); ++r) {
    if (w(static_cast<Eigen::Index>(r)) == 0) continue;
    const double wr = w(static_cast<Eigen::Index>(r)) * inv_s2;
    const Eigen::Index v = rows[r];
    const auto Ui = U.block(3 * v, 0, 3, k);
    A.noalias() += wr * Ui.transpose() * Ui;
    b.noalias() += wr * Ui.transpose() * (y.row(static_cast<Eigen::Index>(r)).transpose() - mu.segment<3>(3 * v));
  }
  A.diagonal() += m.variances->head(k).cwiseInverse();
  Eigen::VectorXd p = Eigen::VectorXd::Zero(m.components->cols());
  p.head(k) = A.ldlt().solve(b);
  return p;
}

std::vector<int> stage_sizes(const PcaFitOptions& o, int k_max) {
  std::vector<int> out;
  for (int s : o.stages) out.push_back(s <= 0 ? k_max : std::min(s, k_max));
  if (out.empty()) out.push_back(k_max);
  return out;
}
}  // namespace

PcaFitResult fit_markers_pca(const PcaModelView& m, const std::vector<int>& vertices, const std::vector<Eigen::Vector3d>& positions,
                             const PcaFitOptions& o) {
  check(m);
  if (vertices.size() != positions.size()) throw_internal("fit_markers_pca: sizes differ");
  if (vertices.size() < 3) throw_usage("a marker-only fit needs at least 3 markers, got " + std::to_string(vertices.size()));
  const int n = static_cast<int>(m.mean->size() / 3);
  for (int v : vertices)
    if (v < 0 || v >= n) throw_usage("marker vertex " + std::to_string(v) + " lies outside the model's " + std::to_string(n));
  const auto count = static_cast<Eigen::Index>(vertices.size());
  mesh::Points markers(count, 3);
  for (Eigen::Index i = 0; i < count; ++i) markers.row(i) = positions[static_cast<size_t>(i)].transpose();
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(count);
  PcaFitResult r;
  r.weights = Eigen::VectorXd::Zero(m.components->cols());
  for (int k : stage_sizes(o, static_cast<int>(m.components->cols())))
    for (int it = 0; it < o.iterations_per_stage; ++it) {
      if (o.cancelled && o.cancelled()) throw_usage("the fit was cancelled");
      const mesh::Points body = model_body(m, r.weights);
      mesh::Points at(count, 3);
      for (Eigen::Index i = 0; i < count; ++i) at.row(i) = body.row(vertices[static_cast<size_t>(i)]);
      rigid(at, markers, ones, r.rotation, r.translation);
      // Markers in the model's frame: R^T (m - t).
      const mesh::Points y = (markers.rowwise() - r.translation.transpose()) * r.rotation;
      r.weights = solve_weights(m, vertices, y, ones, o.marker_sigma_m, k);
    }
  const mesh::Points body = model_body(m, r.weights);
  r.positions = (body * r.rotation.transpose()).rowwise() + r.translation.transpose();
  double ss = 0;
  for (Eigen::Index i = 0; i < count; ++i) ss += (r.positions.row(vertices[static_cast<size_t>(i)]) - markers.row(i)).squaredNorm();
  r.rms_m = std::sqrt(ss / static_cast<double>(count));
  return r;
}

PcaFitResult fit_scan_pca(const PcaModelView& m, const mesh::Triangles& triangles, const mesh::Mesh& scan, const PcaFitOptions& o) {
  check(m);
  if (scan.triangle_count() == 0) throw_input("the scan has no triangles (a point cloud cannot be fitted; mesh it first)");
  scan.validate("the scan");
  const ScanTarget target(scan);
  const int n = static_cast<int>(m.mean->size() / 3);
  std::vector<int> all(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) all[static_cast<size_t>(i)] = i;
  PcaFitResult r;
  r.weights = Eigen::VectorXd::Zero(m.components->cols());
  // Start standing where the scan stands: centred on it across, on its floor.
  {
    const mesh::Points mean_body = model_body(m, r.weights);
    const auto a = mesh::bounding_box(mean_body), b = mesh::bounding_box(scan.positions);
    r.translation << 0.5 * (b.min(0) + b.max(0) - a.min(0) - a.max(0)), b.min(1) - a.min(1), 0.5 * (b.min(2) + b.max(2) - a.min(2) - a.max(2));
  }
  CorrespondenceOptions co;
  co.max_distance = o.max_distance_m;
  co.threads = o.threads;
  Eigen::VectorXd w;
  double ss = 0, sw = 0;
  for (int k : stage_sizes(o, static_cast<int>(m.components->cols())))
    for (int it = 0; it < o.iterations_per_stage; ++it) {
      if (o.cancelled && o.cancelled()) throw_usage("the fit was cancelled");
      const mesh::Points body = model_body(m, r.weights);
      const mesh::Points posed = (body * r.rotation.transpose()).rowwise() + r.translation.transpose();
      const auto cs = data_constraints(target, posed, mesh::vertex_normals(posed, triangles), Eigen::VectorXd(), co, &w);
      mesh::Points targets(n, 3);
      for (int i = 0; i < n; ++i) targets.row(i) = cs[static_cast<size_t>(i)].target;
      rigid(body, targets, w, r.rotation, r.translation);
      const mesh::Points y = (targets.rowwise() - r.translation.transpose()) * r.rotation;
      r.weights = solve_weights(m, all, y, w, o.data_sigma_m, k);
      ss = 0;
      sw = w.sum();
      for (int i = 0; i < n; ++i) ss += w(i) * (posed.row(i) - targets.row(i)).squaredNorm();
    }
  if (!(sw > 0)) throw_input("the scan is nowhere near the model's body (no vertex found a compatible scan point within " +
                             std::to_string(o.max_distance_m) + " m)");
  const mesh::Points body = model_body(m, r.weights);
  r.positions = (body * r.rotation.transpose()).rowwise() + r.translation.transpose();
  r.rms_m = std::sqrt(ss / sw);
  return r;
}

namespace {
// The non-rigid registration without the marker term, from a body already close to the scan.
mesh::Points refine_without_markers(const mesh::Points& start, const mesh::Triangles& triangles, const std::vector<int>& poor_region,
                                    const mesh::Mesh& scan, const PcaFitOptions& options) {
  const std::vector<body::Landmark> no_landmarks;
  const std::vector<scan::Marker> no_markers;
  FitInput in;
  in.template_positions = &start;
  in.template_triangles = &triangles;
  in.landmarks = &no_landmarks;
  in.scan = &scan;
  in.markers = &no_markers;
  in.poor_region = poor_region;
  FitOptions fo;
  fo.use_markers = false;
  fo.threads = options.threads;
  FitControl control;
  control.cancelled = options.cancelled;
  FitSummary r = fit_template(in, fo, control);
  if (r.termination == Termination::cancelled) throw_usage("the fit was cancelled");
  return std::move(r.positions);
}
}  // namespace

MarkerlessResult fit_markerless(const PcaModelView& model, const mesh::Triangles& triangles, const std::vector<int>& poor_region,
                                const mesh::Mesh& scan, bool refine, const PcaFitOptions& options) {
  MarkerlessResult out;
  out.search = fit_scan_pca(model, triangles, scan, options);
  out.positions = out.search.positions;
  if (refine) out.positions = refine_without_markers(out.search.positions, triangles, poor_region, scan, options);
  return out;
}

MarkerlessResult fit_scan_from_markers(const PcaModelView& model, const mesh::Triangles& triangles, const std::vector<int>& poor_region,
                                       const mesh::Mesh& scan, const std::vector<int>& marker_vertices,
                                       const std::vector<Eigen::Vector3d>& marker_positions, const PcaFitOptions& options) {
  MarkerlessResult out;
  out.search = fit_markers_pca(model, marker_vertices, marker_positions, options);
  out.positions = refine_without_markers(out.search.positions, triangles, poor_region, scan, options);
  return out;
}

}  // namespace bodyspace::fit
