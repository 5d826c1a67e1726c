// The scanning heads of a Cyberware-like whole-body scanner: each head rides up a column
// beside the subject and, at every height step, casts a horizontal fan of rays at it.
// What a head records is a range image: one distance (or nothing) per row and column.
#pragma once
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "spatial/triangle_bvh.h"

namespace bodyspace::scan {

struct HeadOptions {
  std::vector<double> angles_deg = {45, 135, 225, 315};  ///< around +y, 0 = in front of the subject (+z)
  double distance_m = 1.35;        ///< from the vertical axis through the body's centre
  double spacing_m = 0.002;        ///< between rays on the body, vertically and horizontally
  double grazing_limit_deg = 78;   ///< hits seen more obliquely than this are dropped
  double noise_m = 0.001;          ///< sigma of the range noise along each ray
  std::uint64_t seed = 1;
};

/// One head's geometry and what it saw.
struct RangeImage {
  Eigen::Vector3d axis_point = Eigen::Vector3d::Zero();  ///< head position at row 0 (y = y0)
  Eigen::Vector3d forward = Eigen::Vector3d::Zero();     ///< horizontal unit direction of the central ray
  Eigen::Vector3d left = Eigen::Vector3d::Zero();        ///< horizontal unit direction, forward x up
  double y0 = 0, dy = 0;           ///< height of row 0 and the step between rows
  double dphi = 0;                 ///< angle between neighbouring rays of a row (radians)
  int rows = 0, cols = 0;
  std::vector<float> range;        ///< rows x cols; distance along the ray, < 0 where nothing was measured
  std::vector<float> cosine;       ///< rows x cols; cosine of incidence of each measurement

  /// Origin and unit direction of the ray of (row, col).
  Eigen::Vector3d origin(int row) const;
  Eigen::Vector3d direction(int col) const;
  /// The measured point of (row, col); meaningful where range >= 0.
  Eigen::Vector3d point(int row, int col) const;
  float at(int row, int col) const { return range[static_cast<size_t>(row) * static_cast<size_t>(cols) + static_cast<size_t>(col)]; }
  int measured_count() const;
  int grazing_dropped = 0;         ///< hits dropped for their angle
};

/// Scans the surface of `bvh` (a closed body; +y up) with every head. Rows start at the
/// floor (the lowest vertex: nothing below it is reachable) and end above the top.
/// Deterministic for a given seed, whatever the thread count.
std::vector<RangeImage> scan_heads(const spatial::TriangleBvh& bvh, const mesh::Points& face_normals,
                                   const HeadOptions& options, int threads = 0);

}  // namespace bodyspace::scan
