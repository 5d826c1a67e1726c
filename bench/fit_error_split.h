// The decomposition of a group of fits' errors against their truths (issue 35), shared by
// bench_bias and bench_coregistration: the vertex error (mean, area-weighted), the field that
// every body of the group shares (the mean over the bodies of each vertex's error, once each
// body's own mean shift is out; split into tangential and normal to the true surface), each
// body's own residual (what is left), the stature bias (the fit's minus the truth's) and the
// error on the vertices the scan did not see. All in mm.
#pragma once
#include <cmath>
#include <vector>

#include "match/sampling.h"
#include "mesh/geometry.h"

namespace bodyspace::bench {

struct FitAgainstTruth {
  const mesh::Points* fit = nullptr;
  const mesh::Points* truth = nullptr;
  const std::vector<bool>* observed = nullptr;  ///< per vertex: seen by the scan
};

struct Split {
  double error = 0, area = 0, field = 0, field_tangential = 0, field_normal = 0, own = 0, stature_bias = 0, unseen = 0;
};

inline double stature(const mesh::Points& p) { return p.col(1).maxCoeff() - p.col(1).minCoeff(); }

inline Split split(const std::vector<FitAgainstTruth>& people, const mesh::Triangles& tri) {
  Split s;
  if (people.empty()) return s;
  const auto n = people.front().truth->rows();
  const auto count = static_cast<double>(people.size());
  std::vector<mesh::Points> e;  // each body's error, its own mean shift out
  mesh::Points field = mesh::Points::Zero(n, 3), normals = mesh::Points::Zero(n, 3);
  for (const FitAgainstTruth& p : people) {
    const mesh::Points d = *p.fit - *p.truth;
    const Eigen::VectorXd len = d.rowwise().norm(), area = match::vertex_areas(*p.truth, tri);
    s.error += 1000 * len.mean() / count;
    s.area += 1000 * len.dot(area) / area.sum() / count;
    s.stature_bias += 1000 * (stature(*p.fit) - stature(*p.truth)) / count;
    double unseen = 0;
    int unseen_n = 0;
    for (Eigen::Index v = 0; v < n; ++v)
      if (!(*p.observed)[static_cast<size_t>(v)]) unseen += len(v), ++unseen_n;
    s.unseen += 1000 * (unseen_n ? unseen / unseen_n : 0) / count;
    e.push_back(d.rowwise() - d.colwise().mean());
    field += e.back() / count;
    normals += mesh::vertex_normals(*p.truth, tri) / count;
  }
  for (Eigen::Index v = 0; v < n; ++v) {
    const Eigen::Vector3d nv = normals.row(v).transpose().normalized(), fv = field.row(v).transpose();
    const double along = fv.dot(nv);
    s.field += 1000 * fv.norm() / static_cast<double>(n);
    s.field_normal += 1000 * std::abs(along) / static_cast<double>(n);
    s.field_tangential += 1000 * (fv - along * nv).norm() / static_cast<double>(n);
  }
  for (const mesh::Points& d : e) s.own += 1000 * (d - field).rowwise().norm().mean() / count;
  return s;
}

}  // namespace bodyspace::bench
