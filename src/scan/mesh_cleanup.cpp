#include "scan/mesh_cleanup.h"

#include <algorithm>
#include <map>

#include "mesh/topology.h"

namespace bodyspace::scan {
namespace {

std::uint64_t edge_key(int a, int b) {
  return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | static_cast<std::uint32_t>(std::max(a, b));
}

// Keeps triangles where keep[t]; then keeps only the vertices still used.
void compact(mesh::Mesh& m, const std::vector<char>& keep) {
  std::vector<int> id(static_cast<size_t>(m.vertex_count()), -1);
  std::vector<int> tris;
  int next = 0;
  for (int f = 0; f < m.triangle_count(); ++f) {
    if (!keep[static_cast<size_t>(f)]) continue;
    for (int k = 0; k < 3; ++k) {
      int& v = id[static_cast<size_t>(m.triangles(f, k))];
      if (v < 0) v = next++;
      tris.push_back(v);
    }
  }
  mesh::Points pos(next, 3);
  for (int v = 0; v < m.vertex_count(); ++v)
    if (id[static_cast<size_t>(v)] >= 0) pos.row(id[static_cast<size_t>(v)]) = m.positions.row(v);
  m = mesh::Mesh{};
  m.positions = std::move(pos);
  m.triangles.resize(static_cast<Eigen::Index>(tris.size() / 3), 3);
  for (size_t i = 0; i < tris.size(); ++i) m.triangles(static_cast<Eigen::Index>(i / 3), static_cast<Eigen::Index>(i % 3)) = tris[i];
}

int remove_non_manifold(mesh::Mesh& m) {
  // Repeat: removing triangles can leave vertices where two fans touch, whose boundary
  // edges may be shared again after a fill; two passes settle it in practice.
  int removed = 0;
  for (int pass = 0; pass < 3; ++pass) {
    std::map<std::uint64_t, int> uses;
    for (int f = 0; f < m.triangle_count(); ++f)
      for (int k = 0; k < 3; ++k) ++uses[edge_key(m.triangles(f, k), m.triangles(f, (k + 1) % 3))];
    std::vector<char> keep(static_cast<size_t>(m.triangle_count()), 1);
    int now = 0;
    for (int f = 0; f < m.triangle_count(); ++f)
      for (int k = 0; k < 3; ++k)
        if (uses[edge_key(m.triangles(f, k), m.triangles(f, (k + 1) % 3))] > 2 && keep[static_cast<size_t>(f)]) {
          keep[static_cast<size_t>(f)] = 0;
          ++now;
        }
    if (!now) break;
    removed += now;
    compact(m, keep);
  }
  return removed;
}

int fill_small_holes(mesh::Mesh& m, const CleanupOptions& o) {
  const auto loops = mesh::boundary_loops(m.triangles, m.vertex_count());
  std::vector<Eigen::RowVector3i> extra;
  std::vector<Eigen::RowVector3d> centres;
  int filled = 0;
  for (const auto& loop : loops) {
    if (loop.size() < 3 || static_cast<int>(loop.size()) > o.max_filled_edges) continue;
    double perimeter = 0;
    Eigen::RowVector3d c = Eigen::RowVector3d::Zero();
    for (size_t k = 0; k < loop.size(); ++k) {
      perimeter += (m.positions.row(loop[k]) - m.positions.row(loop[(k + 1) % loop.size()])).norm();
      c += m.positions.row(loop[k]);
    }
    if (perimeter > o.max_filled_perimeter_m) continue;
    // A fan around the rim's centroid, wound against the rim (whose edges run like their faces).
    const int centre = m.vertex_count() + static_cast<int>(centres.size());
    centres.push_back(c / static_cast<double>(loop.size()));
    for (size_t k = 0; k < loop.size(); ++k) extra.emplace_back(loop[(k + 1) % loop.size()], loop[k], centre);
    ++filled;
  }
  const Eigen::Index v0 = m.positions.rows(), f0 = m.triangles.rows();
  m.positions.conservativeResize(v0 + static_cast<Eigen::Index>(centres.size()), 3);
  for (size_t i = 0; i < centres.size(); ++i) m.positions.row(v0 + static_cast<Eigen::Index>(i)) = centres[i];
  m.triangles.conservativeResize(f0 + static_cast<Eigen::Index>(extra.size()), 3);
  for (size_t i = 0; i < extra.size(); ++i) m.triangles.row(f0 + static_cast<Eigen::Index>(i)) = extra[i];
  return filled;
}

int remove_small_components(mesh::Mesh& m, int min_triangles) {
  const int nv = m.vertex_count(), nf = m.triangle_count();
  std::vector<int> parent(static_cast<size_t>(nv));
  for (int i = 0; i < nv; ++i) parent[static_cast<size_t>(i)] = i;
  auto find = [&](int x) {
    while (parent[static_cast<size_t>(x)] != x) x = parent[static_cast<size_t>(x)] = parent[static_cast<size_t>(parent[static_cast<size_t>(x)])];
    return x;
  };
  for (int f = 0; f < nf; ++f)
    for (int k = 1; k < 3; ++k) {
      const int a = find(m.triangles(f, 0)), b = find(m.triangles(f, k));
      if (a != b) parent[static_cast<size_t>(std::max(a, b))] = std::min(a, b);
    }
  std::vector<int> size(static_cast<size_t>(nv), 0);
  for (int f = 0; f < nf; ++f) ++size[static_cast<size_t>(find(m.triangles(f, 0)))];
  int removed = 0;
  for (int v = 0; v < nv; ++v) removed += find(v) == v && size[static_cast<size_t>(v)] > 0 && size[static_cast<size_t>(v)] < min_triangles;
  std::vector<char> keep(static_cast<size_t>(nf));
  for (int f = 0; f < nf; ++f) keep[static_cast<size_t>(f)] = static_cast<char>(size[static_cast<size_t>(find(m.triangles(f, 0)))] >= min_triangles);
  compact(m, keep);
  return removed;
}

}  // namespace

CleanupStats clean_scan_mesh(mesh::Mesh& m, const CleanupOptions& o) {
  CleanupStats s;
  // Removing triangles opens pinholes and filling can expose new shared edges: two rounds.
  for (int round = 0; round < 2; ++round) {
    s.non_manifold_triangles += remove_non_manifold(m);
    s.filled_holes += fill_small_holes(m, o);
  }
  s.non_manifold_triangles += remove_non_manifold(m);
  s.removed_components = remove_small_components(m, o.min_component_triangles);
  return s;
}

}  // namespace bodyspace::scan
