#include "mesh/decimate.h"

#include <algorithm>
#include <limits>

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>

#include "common/errors.h"
#include "mesh/geometry.h"
#include "mesh/topology.h"

namespace bodyspace::mesh {
namespace {

struct DoubleTraits : public OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
  VertexAttributes(OpenMesh::Attributes::Status);
  EdgeAttributes(OpenMesh::Attributes::Status);
  FaceAttributes(OpenMesh::Attributes::Status | OpenMesh::Attributes::Normal);
};
using OMesh = OpenMesh::TriMesh_ArrayKernelT<DoubleTraits>;

// A binary module that allows every collapse and records which vertex went into which,
// so that each removed fine vertex can be traced to a surviving one.
template <class MeshT>
class ModCollapseRecorder : public OpenMesh::Decimater::ModBaseT<MeshT> {
 public:
  DECIMATING_MODULE(ModCollapseRecorder, MeshT, CollapseRecorder);
  explicit ModCollapseRecorder(MeshT& mesh) : Base(mesh, true) {}
  void postprocess_collapse(const CollapseInfo& ci) override {
    merged_into[static_cast<size_t>(ci.v0.idx())] = ci.v1.idx();
  }
  std::vector<int> merged_into;
};

}  // namespace

Points DecimationResult::upsample(const Points& coarse) const {
  Points fine(static_cast<Eigen::Index>(fine_to_coarse.size()), 3);
  for (size_t i = 0; i < fine_to_coarse.size(); ++i) {
    const SurfacePoint& sp = fine_to_coarse[i];
    const auto r = static_cast<Eigen::Index>(i);
    fine.row(r) = sp.barycentric(0) * coarse.row(triangles(sp.triangle, 0)) +
                  sp.barycentric(1) * coarse.row(triangles(sp.triangle, 1)) +
                  sp.barycentric(2) * coarse.row(triangles(sp.triangle, 2));
  }
  return fine;
}

DecimationResult decimate(const Points& positions, const Triangles& triangles, int target_vertices) {
  if (target_vertices < 4) throw_usage("decimation target must be at least 4 vertices, got " + std::to_string(target_vertices));
  if (triangles.rows() == 0) throw_usage("cannot decimate a mesh without triangles");
  const auto n = static_cast<int>(positions.rows());

  OMesh om;
  om.reserve(static_cast<size_t>(n), static_cast<size_t>(triangles.rows()) * 3 / 2, static_cast<size_t>(triangles.rows()));
  std::vector<OMesh::VertexHandle> vh(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i)
    vh[static_cast<size_t>(i)] = om.add_vertex(OMesh::Point(positions(i, 0), positions(i, 1), positions(i, 2)));
  for (Eigen::Index f = 0; f < triangles.rows(); ++f) {
    // Non-manifold faces are refused by OpenMesh (an invalid handle); they simply do
    // not take part in the decimation, and their vertices are mapped all the same.
    om.add_face(vh[static_cast<size_t>(triangles(f, 0))], vh[static_cast<size_t>(triangles(f, 1))],
                vh[static_cast<size_t>(triangles(f, 2))]);
  }
  om.update_face_normals();

  OpenMesh::Decimater::DecimaterT<OMesh> decimater(om);
  OpenMesh::Decimater::ModQuadricT<OMesh>::Handle quadric;
  OpenMesh::Decimater::ModNormalFlippingT<OMesh>::Handle no_flip;
  typename ModCollapseRecorder<OMesh>::Handle recorder;
  decimater.add(quadric);
  decimater.add(no_flip);
  decimater.add(recorder);
  decimater.module(quadric).unset_max_err();
  decimater.module(recorder).merged_into.assign(static_cast<size_t>(n), -1);
  decimater.initialize();
  decimater.decimate_to(static_cast<size_t>(std::min(target_vertices, n)));
  const std::vector<int>& merged = decimater.module(recorder).merged_into;

  DecimationResult out;
  std::vector<int> fine_to_new(static_cast<size_t>(n), -1);
  for (int i = 0; i < n; ++i) {
    const auto v = vh[static_cast<size_t>(i)];
    if (om.status(v).deleted() || om.is_isolated(v)) continue;
    fine_to_new[static_cast<size_t>(i)] = static_cast<int>(out.coarse_to_fine.size());
    out.coarse_to_fine.push_back(i);
  }
  const auto m = static_cast<Eigen::Index>(out.coarse_to_fine.size());
  out.positions.resize(m, 3);
  for (Eigen::Index i = 0; i < m; ++i) out.positions.row(i) = positions.row(out.coarse_to_fine[static_cast<size_t>(i)]);
  std::vector<int> tri;
  for (const auto f : om.faces()) {
    if (om.status(f).deleted()) continue;
    for (const auto v : om.fv_range(f)) tri.push_back(fine_to_new[static_cast<size_t>(v.idx())]);
  }
  out.triangles.resize(static_cast<Eigen::Index>(tri.size() / 3), 3);
  for (size_t i = 0; i < tri.size(); ++i) out.triangles(static_cast<Eigen::Index>(i / 3), static_cast<Eigen::Index>(i % 3)) = tri[i];

  // Each fine vertex is searched for on the coarse triangles near the surviving vertex
  // its collapses ended in: the 3-ring there covers the region it was merged from.
  const Adjacency ring = vertex_adjacency(out.triangles, static_cast<int>(m));
  const Adjacency fan = vertex_triangles(out.triangles, static_cast<int>(m));
  out.fine_to_coarse.resize(static_cast<size_t>(n));
  std::vector<int> frontier, next, visited_stamp(static_cast<size_t>(m), -1), tri_stamp(static_cast<size_t>(out.triangles.rows()), -1);
  for (int i = 0; i < n; ++i) {
    int r = i;
    while (fine_to_new[static_cast<size_t>(r)] < 0 && merged[static_cast<size_t>(r)] >= 0) r = merged[static_cast<size_t>(r)];
    int root = fine_to_new[static_cast<size_t>(r)];
    const Eigen::Vector3d p = positions.row(i).transpose();
    if (root < 0) {
      // A vertex of a face OpenMesh refused: take the nearest coarse vertex.
      double best = std::numeric_limits<double>::infinity();
      for (Eigen::Index c = 0; c < m; ++c) {
        const double d = (out.positions.row(c).transpose() - p).squaredNorm();
        if (d < best && fan.offsets[static_cast<size_t>(c) + 1] > fan.offsets[static_cast<size_t>(c)]) {
          best = d;
          root = static_cast<int>(c);
        }
      }
    }
    frontier.assign(1, root);
    visited_stamp[static_cast<size_t>(root)] = i;
    double best = std::numeric_limits<double>::infinity();
    SurfacePoint sp;
    for (int depth = 0; depth <= 3; ++depth) {
      next.clear();
      for (int v : frontier) {
        for (int k = fan.offsets[static_cast<size_t>(v)]; k < fan.offsets[static_cast<size_t>(v) + 1]; ++k) {
          const int t = fan.neighbors[static_cast<size_t>(k)];
          if (tri_stamp[static_cast<size_t>(t)] == i) continue;
          tri_stamp[static_cast<size_t>(t)] = i;
          const auto cp = closest_point_on_triangle(p, out.positions.row(out.triangles(t, 0)).transpose(),
                                                    out.positions.row(out.triangles(t, 1)).transpose(),
                                                    out.positions.row(out.triangles(t, 2)).transpose());
          const double d = (cp.point - p).squaredNorm();
          if (d < best) {
            best = d;
            sp.triangle = t;
            sp.barycentric = cp.barycentric;
          }
        }
        if (depth < 3)
          for (int k = ring.offsets[static_cast<size_t>(v)]; k < ring.offsets[static_cast<size_t>(v) + 1]; ++k) {
            const int w = ring.neighbors[static_cast<size_t>(k)];
            if (visited_stamp[static_cast<size_t>(w)] != i) {
              visited_stamp[static_cast<size_t>(w)] = i;
              next.push_back(w);
            }
          }
      }
      frontier.swap(next);
    }
    out.fine_to_coarse[static_cast<size_t>(i)] = sp;
  }
  return out;
}

}  // namespace bodyspace::mesh
