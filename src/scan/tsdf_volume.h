// Fusion of range images into one surface: a block-sparse truncated signed distance
// volume (Curless & Levoy 1996) and its zero set extracted with surface nets. Cells with
// an unobserved corner produce no surface, so holes stay exactly where nothing was seen.
#pragma once
#include <vector>

#include "mesh/mesh.h"
#include "scan/range_scan.h"

namespace bodyspace::scan {

struct FusionOptions {
  double voxel_m = 0.004;    ///< voxel edge; an adult's scan then has about 250k-400k triangles
  double truncation_m = 0.012;   ///< signed distances are clamped to +-truncation (3 voxels)
  double behind_m = 0.008;   ///< how far behind a measured point a voxel still counts as seen (2 voxels)
  double min_weight = 0.05;  ///< a voxel with less accumulated weight is unobserved
  int threads = 0;           ///< 0: the process default (common/parallel.h)
};

class TsdfVolume {
 public:
  /// A volume covering [lo, hi] (metres), allocated block by block where range images see.
  TsdfVolume(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const FusionOptions& options);

  /// Adds every measurement of the heads: allocates the blocks around them, then updates
  /// each allocated voxel from each head (weight = cosine of incidence).
  void integrate(const std::vector<RangeImage>& heads);

  /// The zero set as a triangle mesh, oriented outward (from negative to positive).
  mesh::Mesh extract() const;

  int allocated_blocks() const { return static_cast<int>(blocks_.size()); }

 private:
  static constexpr int kBlock = 8;  // voxels a block side
  struct Block {
    int bx, by, bz;
    std::vector<float> sdf, weight;  // kBlock^3 each
  };
  // Voxel (i, j, k) -> pointer to its block, or nullptr.
  const Block* block_of(int i, int j, int k) const;
  bool voxel(int i, int j, int k, float& sdf) const;  // false when unobserved
  Eigen::Vector3d centre(int i, int j, int k) const;

  FusionOptions options_;
  Eigen::Vector3d origin_;
  int nbx_, nby_, nbz_;
  std::vector<int> index_;  // nbx*nby*nbz -> block id or -1
  std::vector<Block> blocks_;
};

}  // namespace bodyspace::scan
