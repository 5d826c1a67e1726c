#include "scan/score.h"

#include <algorithm>
#include <numeric>

#include "common/errors.h"

namespace bodyspace::scan {

ErrorStats error_stats(std::vector<double> d) {
  ErrorStats s;
  s.count = static_cast<int>(d.size());
  if (d.empty()) return s;
  std::sort(d.begin(), d.end());
  auto quantile = [&](double q) {
    const double at = q * static_cast<double>(d.size() - 1);
    const size_t lo = static_cast<size_t>(at);
    const size_t hi = std::min(lo + 1, d.size() - 1);
    return d[lo] + (at - static_cast<double>(lo)) * (d[hi] - d[lo]);
  };
  s.mean_mm = 1000.0 * std::accumulate(d.begin(), d.end(), 0.0) / static_cast<double>(d.size());
  s.median_mm = 1000.0 * quantile(0.5);
  s.p95_mm = 1000.0 * quantile(0.95);
  s.max_mm = 1000.0 * d.back();
  return s;
}

FitScore score_fit(const mesh::Points& fitted, const mesh::Points& truth, const std::vector<bool>& observed,
                   const spatial::TriangleBvh& scan) {
  if (fitted.rows() != truth.rows() || observed.size() != static_cast<size_t>(truth.rows()))
    throw_usage("score: the fitted body has " + std::to_string(fitted.rows()) + " vertices, the truth " +
                std::to_string(truth.rows()));
  std::vector<double> all, seen, holes, to_scan;
  for (Eigen::Index v = 0; v < truth.rows(); ++v) {
    const double e = (fitted.row(v) - truth.row(v)).norm();
    all.push_back(e);
    if (observed[static_cast<size_t>(v)]) {
      seen.push_back(e);
      to_scan.push_back(scan.closest_point(fitted.row(v).transpose()).distance);
    } else {
      holes.push_back(e);
    }
  }
  return {error_stats(all), error_stats(seen), error_stats(holes), error_stats(to_scan)};
}

}  // namespace bodyspace::scan
