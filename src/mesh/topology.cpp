#include "mesh/topology.h"

#include <algorithm>
#include <cstdint>
#include <unordered_map>

namespace bodyspace::mesh {
namespace {

std::uint64_t edge_key(int a, int b) {
  const auto lo = static_cast<std::uint32_t>(std::min(a, b)), hi = static_cast<std::uint32_t>(std::max(a, b));
  return (static_cast<std::uint64_t>(lo) << 32) | hi;
}

// Every directed half-edge (a -> b) tagged with its undirected key, sorted by key so that
// the uses of one edge are adjacent.
struct HalfEdge {
  std::uint64_t key;
  int from, to;
};
std::vector<HalfEdge> sorted_half_edges(const Triangles& triangles) {
  std::vector<HalfEdge> he;
  he.reserve(static_cast<size_t>(triangles.rows()) * 3);
  for (Eigen::Index f = 0; f < triangles.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = triangles(f, k), b = triangles(f, (k + 1) % 3);
      he.push_back({edge_key(a, b), a, b});
    }
  std::sort(he.begin(), he.end(), [](const HalfEdge& x, const HalfEdge& y) { return x.key < y.key; });
  return he;
}

}  // namespace

std::vector<std::pair<int, int>> unique_edges(const Triangles& triangles) {
  std::vector<std::pair<int, int>> edges;
  const auto he = sorted_half_edges(triangles);
  for (size_t i = 0; i < he.size(); ++i)
    if (i == 0 || he[i].key != he[i - 1].key)
      edges.emplace_back(std::min(he[i].from, he[i].to), std::max(he[i].from, he[i].to));
  return edges;
}

std::vector<std::pair<int, int>> boundary_edges(const Triangles& triangles) {
  std::vector<std::pair<int, int>> edges;
  const auto he = sorted_half_edges(triangles);
  for (size_t i = 0; i < he.size();) {
    size_t j = i + 1;
    while (j < he.size() && he[j].key == he[i].key) ++j;
    if (j - i == 1) edges.emplace_back(he[i].from, he[i].to);
    i = j;
  }
  std::sort(edges.begin(), edges.end());
  return edges;
}

std::vector<std::uint8_t> boundary_edge_mask(const Triangles& triangles, int vertex_count) {
  const auto nf = static_cast<size_t>(triangles.rows());
  // Counting sort of the 3 nf half-edges by their lower vertex: each bucket is small (a
  // vertex's edges to higher neighbours), so duplicates are found by a scan of the bucket.
  std::vector<int> start(static_cast<size_t>(vertex_count) + 1, 0);
  for (size_t f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const auto e = static_cast<Eigen::Index>(f);
      ++start[static_cast<size_t>(std::min(triangles(e, k), triangles(e, (k + 1) % 3))) + 1];
    }
  for (size_t v = 0; v < static_cast<size_t>(vertex_count); ++v) start[v + 1] += start[v];
  struct Use {
    int other;  // the higher vertex
    int slot;   // 3 f + k
  };
  std::vector<Use> uses(3 * nf);
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (size_t f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const auto e = static_cast<Eigen::Index>(f);
      const int a = triangles(e, k), b = triangles(e, (k + 1) % 3);
      uses[static_cast<size_t>(fill[static_cast<size_t>(std::min(a, b))]++)] = {std::max(a, b),
                                                                                static_cast<int>(3 * f) + k};
    }
  std::vector<std::uint8_t> mask(nf, 0);
  for (size_t v = 0; v < static_cast<size_t>(vertex_count); ++v)
    for (int i = start[v]; i < start[v + 1]; ++i) {
      bool shared = false;
      for (int j = start[v]; j < start[v + 1] && !shared; ++j)
        shared = j != i && uses[static_cast<size_t>(j)].other == uses[static_cast<size_t>(i)].other;
      if (!shared) {
        const int slot = uses[static_cast<size_t>(i)].slot;
        mask[static_cast<size_t>(slot / 3)] |= static_cast<std::uint8_t>(1u << (slot % 3));
      }
    }
  return mask;
}

std::vector<bool> boundary_vertices(const Triangles& triangles, int vertex_count) {
  std::vector<bool> on(static_cast<size_t>(vertex_count), false);
  for (const auto& [a, b] : boundary_edges(triangles)) {
    on[static_cast<size_t>(a)] = true;
    on[static_cast<size_t>(b)] = true;
  }
  return on;
}

std::vector<std::vector<int>> boundary_loops(const Triangles& triangles, int vertex_count) {
  const auto edges = boundary_edges(triangles);  // sorted by `from`
  std::vector<char> used(edges.size(), 0);
  // First outgoing boundary edge of each vertex (edges are sorted by source).
  std::vector<int> first(static_cast<size_t>(vertex_count) + 1, -1);
  for (size_t i = edges.size(); i-- > 0;) first[static_cast<size_t>(edges[i].first)] = static_cast<int>(i);
  auto next_unused = [&](int v) -> int {
    int i = first[static_cast<size_t>(v)];
    if (i < 0) return -1;
    for (; static_cast<size_t>(i) < edges.size() && edges[static_cast<size_t>(i)].first == v; ++i)
      if (!used[static_cast<size_t>(i)]) return i;
    return -1;
  };
  std::vector<std::vector<int>> loops;
  for (size_t start = 0; start < edges.size(); ++start) {
    if (used[start]) continue;
    std::vector<int> loop;
    int e = static_cast<int>(start);
    while (e >= 0) {
      used[static_cast<size_t>(e)] = 1;
      loop.push_back(edges[static_cast<size_t>(e)].first);
      const int to = edges[static_cast<size_t>(e)].second;
      if (to == edges[start].first) break;
      e = next_unused(to);
    }
    loops.push_back(std::move(loop));
  }
  return loops;
}

namespace {
// Compressed rows from the (row, entry) pairs `each` yields (each(emit) calls emit(row,
// entry) for every pair, the same pairs each time): counted, placed, then each row sorted and
// its repeats dropped. Linear but for the rows' own short sorts (a sort of all the pairs took
// 0.15 s on a 190,000-vertex scan, measured).
template <class Each>
Adjacency compress(int vertex_count, const Each& each) {
  Adjacency adj;
  adj.offsets.assign(static_cast<size_t>(vertex_count) + 1, 0);
  each([&](int row, int) { ++adj.offsets[static_cast<size_t>(row) + 1]; });
  for (size_t v = 0; v < static_cast<size_t>(vertex_count); ++v) adj.offsets[v + 1] += adj.offsets[v];
  adj.neighbors.resize(static_cast<size_t>(adj.offsets.back()));
  std::vector<int> cursor(adj.offsets.begin(), adj.offsets.end() - 1);
  each([&](int row, int entry) { adj.neighbors[static_cast<size_t>(cursor[static_cast<size_t>(row)]++)] = entry; });
  int out = 0;
  for (size_t v = 0; v < static_cast<size_t>(vertex_count); ++v) {
    const auto first = adj.neighbors.begin() + adj.offsets[v], last = adj.neighbors.begin() + adj.offsets[v + 1];
    std::sort(first, last);
    const auto end = std::unique(first, last);
    adj.offsets[v] = out;
    for (auto it = first; it != end; ++it) adj.neighbors[static_cast<size_t>(out++)] = *it;
  }
  adj.offsets.back() = out;
  adj.neighbors.resize(static_cast<size_t>(out));
  return adj;
}
}  // namespace

Adjacency vertex_adjacency(const Triangles& triangles, int vertex_count) {
  return compress(vertex_count, [&](const auto& emit) {
    for (Eigen::Index f = 0; f < triangles.rows(); ++f)
      for (int k = 0; k < 3; ++k) {
        const int a = triangles(f, k), b = triangles(f, (k + 1) % 3);
        emit(a, b);
        emit(b, a);
      }
  });
}

Adjacency vertex_triangles(const Triangles& triangles, int vertex_count) {
  return compress(vertex_count, [&](const auto& emit) {
    for (Eigen::Index f = 0; f < triangles.rows(); ++f)
      for (int k = 0; k < 3; ++k) emit(triangles(f, k), static_cast<int>(f));
  });
}

std::vector<int> vertex_components(const Triangles& triangles, int vertex_count, int* count) {
  // Union-find with path halving: linear in practice, no adjacency lists to build.
  std::vector<int> up(static_cast<size_t>(vertex_count));
  for (int v = 0; v < vertex_count; ++v) up[static_cast<size_t>(v)] = v;
  auto find = [&](int v) {
    while (up[static_cast<size_t>(v)] != v) v = up[static_cast<size_t>(v)] = up[static_cast<size_t>(up[static_cast<size_t>(v)])];
    return v;
  };
  for (Eigen::Index f = 0; f < triangles.rows(); ++f)
    for (int k = 1; k < 3; ++k) {
      const int a = find(triangles(f, 0)), b = find(triangles(f, k));
      if (a != b) up[static_cast<size_t>(std::max(a, b))] = std::min(a, b);
    }
  std::vector<int> id(static_cast<size_t>(vertex_count), -1), out(static_cast<size_t>(vertex_count));
  int next = 0;
  for (int v = 0; v < vertex_count; ++v) {
    const int r = find(v);
    if (id[static_cast<size_t>(r)] < 0) id[static_cast<size_t>(r)] = next++;
    out[static_cast<size_t>(v)] = id[static_cast<size_t>(r)];
  }
  if (count) *count = next;
  return out;
}

}  // namespace bodyspace::mesh
