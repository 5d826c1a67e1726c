#include "scan/tsdf_volume.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <unordered_map>

#include "common/parallel.h"

namespace bodyspace::scan {

TsdfVolume::TsdfVolume(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const FusionOptions& options)
    : options_(options) {
  const double h = options.voxel_m;
  const double margin = options.truncation_m + 2 * h;
  origin_ = lo - Eigen::Vector3d::Constant(margin);
  const Eigen::Vector3d size = hi - lo + Eigen::Vector3d::Constant(2 * margin);
  auto blocks = [&](double extent) { return static_cast<int>(std::ceil(extent / h / kBlock)) + 1; };
  nbx_ = blocks(size(0));
  nby_ = blocks(size(1));
  nbz_ = blocks(size(2));
  index_.assign(static_cast<size_t>(nbx_) * static_cast<size_t>(nby_) * static_cast<size_t>(nbz_), -1);
}

Eigen::Vector3d TsdfVolume::centre(int i, int j, int k) const {
  return origin_ + options_.voxel_m * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5);
}

const TsdfVolume::Block* TsdfVolume::block_of(int i, int j, int k) const {
  if (i < 0 || j < 0 || k < 0) return nullptr;
  const int bx = i / kBlock, by = j / kBlock, bz = k / kBlock;
  if (bx >= nbx_ || by >= nby_ || bz >= nbz_) return nullptr;
  const int id = index_[(static_cast<size_t>(bz) * static_cast<size_t>(nby_) + static_cast<size_t>(by)) *
                            static_cast<size_t>(nbx_) +
                        static_cast<size_t>(bx)];
  return id < 0 ? nullptr : &blocks_[static_cast<size_t>(id)];
}

bool TsdfVolume::voxel(int i, int j, int k, float& sdf) const {
  const Block* b = block_of(i, j, k);
  if (!b) return false;
  const size_t at = (static_cast<size_t>(k % kBlock) * kBlock + static_cast<size_t>(j % kBlock)) * kBlock +
                    static_cast<size_t>(i % kBlock);
  if (b->weight[at] < options_.min_weight) return false;
  sdf = b->sdf[at];
  return true;
}

void TsdfVolume::integrate(const std::vector<RangeImage>& heads) {
  const double h = options_.voxel_m, T = options_.truncation_m;
  const double block_m = h * kBlock;
  // 1. Allocate every block within the truncation band of a measured point.
  for (const RangeImage& head : heads)
    for (int r = 0; r < head.rows; ++r)
      for (int c = 0; c < head.cols; ++c) {
        if (head.at(r, c) < 0) continue;
        const Eigen::Vector3d p = head.point(r, c) - origin_;
        std::array<int, 3> lo{}, hi{};
        for (int a = 0; a < 3; ++a) {
          lo[static_cast<size_t>(a)] = std::max(0, static_cast<int>(std::floor((p(a) - T) / block_m)));
          hi[static_cast<size_t>(a)] = static_cast<int>(std::floor((p(a) + T) / block_m));
        }
        hi[0] = std::min(hi[0], nbx_ - 1);
        hi[1] = std::min(hi[1], nby_ - 1);
        hi[2] = std::min(hi[2], nbz_ - 1);
        for (int bz = lo[2]; bz <= hi[2]; ++bz)
          for (int by = lo[1]; by <= hi[1]; ++by)
            for (int bx = lo[0]; bx <= hi[0]; ++bx) {
              int& id = index_[(static_cast<size_t>(bz) * static_cast<size_t>(nby_) + static_cast<size_t>(by)) *
                                   static_cast<size_t>(nbx_) +
                               static_cast<size_t>(bx)];
              if (id >= 0) continue;
              id = static_cast<int>(blocks_.size());
              constexpr size_t n = kBlock * kBlock * kBlock;
              blocks_.push_back({bx, by, bz, std::vector<float>(n, 0.0f), std::vector<float>(n, 0.0f)});
            }
      }
  // 2. Update each voxel of each block from each head, in head order (deterministic).
  const double behind = options_.behind_m;
  auto update_block = [&](Block& b) {
    for (int z = 0; z < kBlock; ++z)
      for (int y = 0; y < kBlock; ++y)
        for (int x = 0; x < kBlock; ++x) {
          const Eigen::Vector3d v = centre(b.bx * kBlock + x, b.by * kBlock + y, b.bz * kBlock + z);
          const size_t at =
              (static_cast<size_t>(z) * kBlock + static_cast<size_t>(y)) * kBlock + static_cast<size_t>(x);
          double sum = b.sdf[at] * b.weight[at], weight = b.weight[at];
          for (const RangeImage& head : heads) {
            const int row = static_cast<int>(std::lround((v(1) - head.y0) / head.dy));
            if (row < 0 || row >= head.rows) continue;
            const double dx = v(0) - head.axis_point(0), dz = v(2) - head.axis_point(2);
            const double f = dx * head.forward(0) + dz * head.forward(2);
            if (f <= 0) continue;
            const double l = dx * head.left(0) + dz * head.left(2);
            const int col = static_cast<int>(std::lround(std::atan2(l, f) / head.dphi + 0.5 * (head.cols - 1)));
            if (col < 0 || col >= head.cols) continue;
            const float range = head.at(row, col);
            if (range < 0) continue;
            const double w =
                head.cosine[static_cast<size_t>(row) * static_cast<size_t>(head.cols) + static_cast<size_t>(col)];
            // Distance along the ray times the cosine of incidence approximates the distance
            // along the surface normal, which is what the volume stores.
            const double sdf = (range - std::sqrt(dx * dx + dz * dz)) * w;
            if (sdf < -behind) continue;  // hidden behind what the head saw
            sum += w * std::clamp(sdf / T, -1.0, 1.0);
            weight += w;
          }
          b.weight[at] = static_cast<float>(weight);
          b.sdf[at] = weight > 0 ? static_cast<float>(sum / weight) : 0.0f;
        }
  };
  parallel_for(static_cast<std::int64_t>(blocks_.size()), options_.threads,
               [&](std::int64_t i, int) { update_block(blocks_[static_cast<size_t>(i)]); });
}

namespace {

// Surface-nets cell tables: a cell's 8 corners (offsets from its first voxel) and the 12
// edges between them.
constexpr int kNetCorner[8][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}};
constexpr int kNetEdge[12][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3},
                                 {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};

// The cell at voxel (i, j, k) gets a vertex when its 8 corners are all observed and differ in
// sign; `offset` is then the mean of the zero crossings on its edges, in voxels from the
// first voxel's centre. `sample(i, j, k, sdf)` is the volume's voxel().
template <class Sample>
bool net_vertex_offset(const Sample& sample, int i, int j, int k, Eigen::Vector3d& offset) {
  float s[8];
  bool ok = true;
  int negative = 0;
  for (int c = 0; c < 8 && ok; ++c) {
    ok = sample(i + kNetCorner[c][0], j + kNetCorner[c][1], k + kNetCorner[c][2], s[c]);
    negative += ok && s[c] < 0;
  }
  if (!ok || negative == 0 || negative == 8) return false;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  int crossings = 0;
  for (const auto& e : kNetEdge) {
    const float a = s[e[0]], bb = s[e[1]];
    if ((a < 0) == (bb < 0)) continue;
    const double t = a / (a - bb);
    for (int d = 0; d < 3; ++d) sum(d) += kNetCorner[e[0]][d] + t * (kNetCorner[e[1]][d] - kNetCorner[e[0]][d]);
    ++crossings;
  }
  offset = sum / crossings;
  return true;
}

// The mesh as surface nets builds it: vertices keyed by their cell, then quads between them.
class NetMesh {
 public:
  NetMesh(int nx, int ny) : nx_(nx), ny_(ny) {}

  void add_vertex(int i, int j, int k, const Eigen::Vector3d& p) {
    cell_vertex_.emplace(key(i, j, k), static_cast<int>(pos_.size() / 3));
    pos_.insert(pos_.end(), {p(0), p(1), p(2)});
  }

  // The vertex of cell (i, j, k), or -1 when the cell has none.
  int vertex_at(int i, int j, int k) const {
    const auto it = cell_vertex_.find(key(i, j, k));
    return it == cell_vertex_.end() ? -1 : it->second;
  }

  // Two triangles, split along the shorter diagonal.
  void add_quad(int q0, int q1, int q2, int q3) {
    if ((point(q0) - point(q2)).squaredNorm() <= (point(q1) - point(q3)).squaredNorm()) {
      tri_.insert(tri_.end(), {q0, q1, q2, q0, q2, q3});
    } else {
      tri_.insert(tri_.end(), {q0, q1, q3, q1, q2, q3});
    }
  }

  mesh::Mesh to_mesh() const {
    mesh::Mesh out;
    out.positions.resize(static_cast<Eigen::Index>(pos_.size() / 3), 3);
    for (size_t i = 0; i < pos_.size(); ++i)
      out.positions(static_cast<Eigen::Index>(i / 3), static_cast<Eigen::Index>(i % 3)) = pos_[i];
    out.triangles.resize(static_cast<Eigen::Index>(tri_.size() / 3), 3);
    for (size_t i = 0; i < tri_.size(); ++i)
      out.triangles(static_cast<Eigen::Index>(i / 3), static_cast<Eigen::Index>(i % 3)) = tri_[i];
    return out;
  }

 private:
  std::uint64_t key(int i, int j, int k) const {
    return (static_cast<std::uint64_t>(k) * static_cast<std::uint64_t>(ny_) + static_cast<std::uint64_t>(j)) *
               static_cast<std::uint64_t>(nx_) +
           static_cast<std::uint64_t>(i);
  }
  Eigen::Vector3d point(int v) const {
    return Eigen::Vector3d(pos_[3 * static_cast<size_t>(v)], pos_[3 * static_cast<size_t>(v) + 1],
                           pos_[3 * static_cast<size_t>(v) + 2]);
  }

  int nx_, ny_;
  std::unordered_map<std::uint64_t, int> cell_vertex_;
  std::vector<double> pos_;
  std::vector<int> tri_;
};

// Faces: one quad per lattice edge from voxel (i, j, k) with a sign change, joining the four
// cells around it.
template <class Sample>
void add_net_quads(const Sample& sample, int i, int j, int k, NetMesh& net) {
  float sa;
  if (!sample(i, j, k, sa)) return;
  for (int axis = 0; axis < 3; ++axis) {
    const int e[3] = {axis == 0, axis == 1, axis == 2};
    float sb;
    if (!sample(i + e[0], j + e[1], k + e[2], sb)) continue;
    if ((sa < 0) == (sb < 0)) continue;
    // (axis, u, v) right-handed: the quad's cells in counter-clockwise order about +axis.
    const int u[3] = {axis == 2, axis == 0, axis == 1};
    const int v[3] = {axis == 1, axis == 2, axis == 0};
    const int c0 = net.vertex_at(i - u[0] - v[0], j - u[1] - v[1], k - u[2] - v[2]);
    const int c1 = net.vertex_at(i - v[0], j - v[1], k - v[2]);
    const int c2 = net.vertex_at(i, j, k);
    const int c3 = net.vertex_at(i - u[0], j - u[1], k - u[2]);
    if (c0 < 0 || c1 < 0 || c2 < 0 || c3 < 0) continue;
    if (sa < 0)
      net.add_quad(c0, c1, c2, c3);  // inside at (i,j,k): the surface faces +axis
    else
      net.add_quad(c3, c2, c1, c0);
  }
}

}  // namespace

mesh::Mesh TsdfVolume::extract() const {
  const double h = options_.voxel_m;
  const auto sample = [this](int i, int j, int k, float& sdf) { return voxel(i, j, k, sdf); };
  // Cells are visited in block order, so vertex ids are deterministic.
  const auto for_each_allocated_voxel = [this](auto&& visit) {
    for (const Block& b : blocks_)
      for (int z = 0; z < kBlock; ++z)
        for (int y = 0; y < kBlock; ++y)
          for (int x = 0; x < kBlock; ++x) visit(b.bx * kBlock + x, b.by * kBlock + y, b.bz * kBlock + z);
  };
  NetMesh net(nbx_ * kBlock, nby_ * kBlock);
  for_each_allocated_voxel([&](int i, int j, int k) {
    Eigen::Vector3d offset;
    if (net_vertex_offset(sample, i, j, k, offset)) net.add_vertex(i, j, k, centre(i, j, k) + h * offset);
  });
  for_each_allocated_voxel([&](int i, int j, int k) { add_net_quads(sample, i, j, k, net); });
  return net.to_mesh();
}

}  // namespace bodyspace::scan
