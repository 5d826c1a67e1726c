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

namespace {

// OpenMesh's half-edge copy of the mesh, with handles in input order (vh[i] is vertex i).
OMesh to_open_mesh(const Points& positions, const Triangles& triangles, std::vector<OMesh::VertexHandle>& vh) {
  const auto n = static_cast<int>(positions.rows());
  OMesh om;
  om.reserve(static_cast<size_t>(n), static_cast<size_t>(triangles.rows()) * 3 / 2, static_cast<size_t>(triangles.rows()));
  vh.assign(static_cast<size_t>(n), OMesh::VertexHandle());
  for (int i = 0; i < n; ++i)
    vh[static_cast<size_t>(i)] = om.add_vertex(OMesh::Point(positions(i, 0), positions(i, 1), positions(i, 2)));
  for (Eigen::Index f = 0; f < triangles.rows(); ++f) {
    // Non-manifold faces are refused by OpenMesh (an invalid handle); they simply do
    // not take part in the decimation, and their vertices are mapped all the same.
    om.add_face(vh[static_cast<size_t>(triangles(f, 0))], vh[static_cast<size_t>(triangles(f, 1))],
                vh[static_cast<size_t>(triangles(f, 2))]);
  }
  om.update_face_normals();
  return om;
}

// Quadric-error collapses (no normal flips) down to `target` vertices; returns, per fine
// vertex, the vertex it was merged into (-1 when it was never collapsed).
std::vector<int> collapse_to(OMesh& om, int n, int target) {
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
  decimater.decimate_to(static_cast<size_t>(target));
  return decimater.module(recorder).merged_into;
}

// Fills out.coarse_to_fine and out.positions with the surviving (non-deleted, non-isolated)
// vertices in input order; returns each fine vertex's coarse index, or -1 when it is gone.
std::vector<int> keep_surviving_vertices(const OMesh& om, const std::vector<OMesh::VertexHandle>& vh,
                                         const Points& positions, DecimationResult& out) {
  const auto n = static_cast<int>(positions.rows());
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
  return fine_to_new;
}

// The faces left after decimation, in OpenMesh's face order, on the coarse vertex indices.
Triangles remaining_triangles(const OMesh& om, const std::vector<int>& fine_to_new) {
  std::vector<int> tri;
  for (const auto f : om.faces()) {
    if (om.status(f).deleted()) continue;
    for (const auto v : om.fv_range(f)) tri.push_back(fine_to_new[static_cast<size_t>(v.idx())]);
  }
  Triangles triangles(static_cast<Eigen::Index>(tri.size() / 3), 3);
  for (size_t i = 0; i < tri.size(); ++i) triangles(static_cast<Eigen::Index>(i / 3), static_cast<Eigen::Index>(i % 3)) = tri[i];
  return triangles;
}

// Finds, for each fine vertex, the closest point on the coarse surface near the surviving
// vertex its collapses ended in. Stamps (the fine vertex's index) mark what one search has
// already visited, so that the buffers are reused across vertices without clearing.
class FineVertexLocator {
 public:
  // The search depth in rings: the 3-ring covers the region a vertex was merged from.
  static constexpr int kRingDepth = 3;

  FineVertexLocator(const DecimationResult& coarse, const std::vector<int>& fine_to_new, const std::vector<int>& merged)
      : coarse_(coarse),
        fine_to_new_(fine_to_new),
        merged_(merged),
        m_(static_cast<int>(coarse.positions.rows())),
        ring_(vertex_adjacency(coarse.triangles, m_)),
        fan_(vertex_triangles(coarse.triangles, m_)),
        visited_stamp_(static_cast<size_t>(m_), -1),
        tri_stamp_(static_cast<size_t>(coarse.triangles.rows()), -1) {}

  SurfacePoint locate(int i, const Eigen::Vector3d& p) {
    const int root = start_vertex(i, p);
    frontier_.assign(1, root);
    visited_stamp_[static_cast<size_t>(root)] = i;
    double best = std::numeric_limits<double>::infinity();
    SurfacePoint sp;
    for (int depth = 0; depth <= kRingDepth; ++depth) {
      next_.clear();
      for (int v : frontier_) {
        closest_on_fan(v, i, p, best, sp);
        if (depth < kRingDepth) push_unvisited_neighbours(v, i);
      }
      frontier_.swap(next_);
    }
    return sp;
  }

 private:
  // The surviving vertex fine vertex i's chain of collapses ended in.
  int start_vertex(int i, const Eigen::Vector3d& p) const {
    int r = i;
    while (fine_to_new_[static_cast<size_t>(r)] < 0 && merged_[static_cast<size_t>(r)] >= 0) r = merged_[static_cast<size_t>(r)];
    const int root = fine_to_new_[static_cast<size_t>(r)];
    return root >= 0 ? root : nearest_vertex_with_triangles(p);
  }

  // A vertex of a face OpenMesh refused: take the nearest coarse vertex.
  int nearest_vertex_with_triangles(const Eigen::Vector3d& p) const {
    int root = -1;
    double best = std::numeric_limits<double>::infinity();
    for (Eigen::Index c = 0; c < m_; ++c) {
      const double d = (coarse_.positions.row(c).transpose() - p).squaredNorm();
      if (d < best && fan_.offsets[static_cast<size_t>(c) + 1] > fan_.offsets[static_cast<size_t>(c)]) {
        best = d;
        root = static_cast<int>(c);
      }
    }
    return root;
  }

  // Tests the triangles around coarse vertex v not yet tested for fine vertex i.
  void closest_on_fan(int v, int i, const Eigen::Vector3d& p, double& best, SurfacePoint& sp) {
    const Points& x = coarse_.positions;
    const Triangles& t3 = coarse_.triangles;
    for (int k = fan_.offsets[static_cast<size_t>(v)]; k < fan_.offsets[static_cast<size_t>(v) + 1]; ++k) {
      const int t = fan_.neighbors[static_cast<size_t>(k)];
      if (tri_stamp_[static_cast<size_t>(t)] == i) continue;
      tri_stamp_[static_cast<size_t>(t)] = i;
      const auto cp = closest_point_on_triangle(p, x.row(t3(t, 0)).transpose(), x.row(t3(t, 1)).transpose(),
                                                x.row(t3(t, 2)).transpose());
      const double d = (cp.point - p).squaredNorm();
      if (d < best) {
        best = d;
        sp.triangle = t;
        sp.barycentric = cp.barycentric;
      }
    }
  }

  void push_unvisited_neighbours(int v, int i) {
    for (int k = ring_.offsets[static_cast<size_t>(v)]; k < ring_.offsets[static_cast<size_t>(v) + 1]; ++k) {
      const int w = ring_.neighbors[static_cast<size_t>(k)];
      if (visited_stamp_[static_cast<size_t>(w)] != i) {
        visited_stamp_[static_cast<size_t>(w)] = i;
        next_.push_back(w);
      }
    }
  }

  const DecimationResult& coarse_;
  const std::vector<int>& fine_to_new_;
  const std::vector<int>& merged_;
  int m_;
  Adjacency ring_, fan_;
  std::vector<int> frontier_, next_, visited_stamp_, tri_stamp_;
};

}  // namespace

DecimationResult decimate(const Points& positions, const Triangles& triangles, int target_vertices) {
  if (target_vertices < 4) throw_usage("decimation target must be at least 4 vertices, got " + std::to_string(target_vertices));
  if (triangles.rows() == 0) throw_usage("cannot decimate a mesh without triangles");
  const auto n = static_cast<int>(positions.rows());

  std::vector<OMesh::VertexHandle> vh;
  OMesh om = to_open_mesh(positions, triangles, vh);
  const std::vector<int> merged = collapse_to(om, n, std::min(target_vertices, n));

  DecimationResult out;
  const std::vector<int> fine_to_new = keep_surviving_vertices(om, vh, positions, out);
  out.triangles = remaining_triangles(om, fine_to_new);

  // Each fine vertex is searched for on the coarse triangles near the surviving vertex
  // its collapses ended in.
  FineVertexLocator locator(out, fine_to_new, merged);
  out.fine_to_coarse.resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) out.fine_to_coarse[static_cast<size_t>(i)] = locator.locate(i, positions.row(i).transpose());
  return out;
}

}  // namespace bodyspace::mesh
