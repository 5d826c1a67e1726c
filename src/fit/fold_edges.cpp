#include "fit/fold_edges.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace bodyspace::fit {

std::vector<std::pair<int, int>> fold_edges(const mesh::Points& positions, const Eigen::VectorXd& region_factor,
                                            double radius, const std::vector<std::pair<int, int>>& existing) {
  std::vector<std::pair<int, int>> out;
  if (!(radius > 0) || region_factor.size() != positions.rows()) return out;
  // A uniform grid of cells `radius` wide: each vertex's partners lie in its 27 cells.
  auto cell_of = [&](Eigen::Index v) {
    return Eigen::Vector3i((positions.row(v) / radius).array().floor().cast<int>().transpose());
  };
  auto key = [](const Eigen::Vector3i& c) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(c(0)) & 0x1fffff) << 42) |
           (static_cast<std::uint64_t>(static_cast<std::uint32_t>(c(1)) & 0x1fffff) << 21) |
           (static_cast<std::uint64_t>(static_cast<std::uint32_t>(c(2)) & 0x1fffff));
  };
  std::unordered_map<std::uint64_t, std::vector<int>> grid;
  std::vector<int> members;
  for (Eigen::Index v = 0; v < positions.rows(); ++v)
    if (region_factor(v) < 1) {
      grid[key(cell_of(v))].push_back(static_cast<int>(v));
      members.push_back(static_cast<int>(v));
    }
  const double r2 = radius * radius;
  for (int v : members) {
    const Eigen::Vector3i c = cell_of(v);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const auto it = grid.find(key(c + Eigen::Vector3i(dx, dy, dz)));
          if (it == grid.end()) continue;
          for (int w : it->second)
            if (w > v && (positions.row(v) - positions.row(w)).squaredNorm() <= r2) out.emplace_back(v, w);
        }
  }
  std::sort(out.begin(), out.end());
  std::vector<std::pair<int, int>> sorted_existing = existing;
  std::sort(sorted_existing.begin(), sorted_existing.end());
  std::vector<std::pair<int, int>> fresh;
  std::set_difference(out.begin(), out.end(), sorted_existing.begin(), sorted_existing.end(), std::back_inserter(fresh));
  return fresh;
}

}  // namespace bodyspace::fit
