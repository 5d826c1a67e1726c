#include "scan/range_scan.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <cmath>

#include "common/parallel.h"
#include "common/random.h"
#include "mesh/geometry.h"

namespace bodyspace::scan {

Eigen::Vector3d RangeImage::origin(int row) const { return axis_point + Eigen::Vector3d(0, row * dy, 0); }

Eigen::Vector3d RangeImage::direction(int col) const {
  const double phi = (col - 0.5 * (cols - 1)) * dphi;
  return std::cos(phi) * forward + std::sin(phi) * left;
}

Eigen::Vector3d RangeImage::point(int row, int col) const {
  return origin(row) + static_cast<double>(at(row, col)) * direction(col);
}

int RangeImage::measured_count() const {
  return static_cast<int>(std::count_if(range.begin(), range.end(), [](float r) { return r >= 0; }));
}

std::vector<RangeImage> scan_heads(const spatial::TriangleBvh& bvh, const mesh::Points& face_normals,
                                   const HeadOptions& o, int threads) {
  const auto box = mesh::bounding_box(bvh.positions());
  const Eigen::Vector3d centre = 0.5 * (box.min + box.max);
  const double cos_limit = std::cos(o.grazing_limit_deg * M_PI / 180.0);
  // The fan covers the body's widest horizontal extent seen from the head, with margin.
  const double half_width = 0.5 * std::hypot(box.extent()(0), box.extent()(2)) + 0.05;
  std::vector<RangeImage> heads(o.angles_deg.size());
  for (size_t k = 0; k < heads.size(); ++k) {
    RangeImage& h = heads[k];
    const double a = o.angles_deg[k] * M_PI / 180.0;
    const Eigen::Vector3d out(std::sin(a), 0, std::cos(a));  // from the axis towards the head
    h.forward = -out;
    h.left = h.forward.cross(Eigen::Vector3d::UnitY()).normalized();
    // The first row grazes the floor: half a step above the lowest point.
    h.y0 = box.min(1) + 0.5 * o.spacing_m;
    h.dy = o.spacing_m;
    h.axis_point = Eigen::Vector3d(centre(0), h.y0, centre(2)) + o.distance_m * out;
    // Rays `spacing` apart where they meet the body's front, a little nearer than the axis.
    h.dphi = o.spacing_m / std::max(0.3, o.distance_m - 0.15);
    h.cols = 2 * static_cast<int>(std::ceil(std::atan(half_width / o.distance_m) / h.dphi)) + 1;
    h.rows = static_cast<int>(std::floor((box.max(1) + 0.02 - h.y0) / h.dy)) + 1;
    h.range.assign(static_cast<size_t>(h.rows) * static_cast<size_t>(h.cols), -1.0f);
    h.cosine.assign(h.range.size(), 0.0f);
  }
  // Work is split by (head, row); each row has its own random stream, so the noise does
  // not depend on which thread took it.
  std::vector<std::pair<int, int>> jobs;
  for (size_t k = 0; k < heads.size(); ++k)
    for (int r = 0; r < heads[k].rows; ++r) jobs.emplace_back(static_cast<int>(k), r);
  std::vector<std::atomic<int>> dropped(heads.size());
  parallel_for(static_cast<std::int64_t>(jobs.size()), threads, [&](std::int64_t j, int) {
    const auto [k, r] = jobs[static_cast<size_t>(j)];
    RangeImage& h = heads[static_cast<size_t>(k)];
    Random rng = Random::stream(o.seed, (static_cast<std::uint64_t>(k) << 32) | static_cast<std::uint64_t>(r));
    const Eigen::Vector3d org = h.origin(r);
    int drop = 0;
    for (int c = 0; c < h.cols; ++c) {
      const Eigen::Vector3d dir = h.direction(c);
      const auto hit = bvh.intersect(org, dir, 0.0, 2.0 * o.distance_m + 1.0);
      const double noise = rng.normal(0.0, o.noise_m);  // drawn for every ray: the stream stays aligned
      if (!hit.hit) continue;
      const double cosine = -dir.dot(face_normals.row(hit.triangle).transpose());
      if (cosine < cos_limit) {
        ++drop;
        continue;
      }
      const size_t at = static_cast<size_t>(r) * static_cast<size_t>(h.cols) + static_cast<size_t>(c);
      h.range[at] = static_cast<float>(hit.t + noise);
      h.cosine[at] = static_cast<float>(cosine);
    }
    dropped[static_cast<size_t>(k)] += drop;
  });
  for (size_t k = 0; k < heads.size(); ++k) heads[k].grazing_dropped = dropped[k];
  return heads;
}

}  // namespace bodyspace::scan
