#include "anthropometry/extremum_search.h"

#include <algorithm>
#include <cmath>

namespace bodyspace::anthropometry {
namespace {

constexpr int kGoldenSections = 9;  // the bracket of two grid steps shrinks to 1/38 of it
constexpr int kEdgeBisections = 4;  // a plateau's end to a sixteenth of a grid step

}  // namespace

std::optional<Peak> find_peak(double lo, double hi, const std::function<double(double)>& f) {
  if (lo > hi) std::swap(lo, hi);
  const int n = std::max(4, static_cast<int>(std::ceil((hi - lo) / kSearchStep)));
  Peak p;
  p.lo = lo, p.step = (hi - lo) / n;
  p.samples.resize(static_cast<std::size_t>(n) + 1);
  int best = -1;
  double best_value = -std::numeric_limits<double>::infinity();
  for (int i = 0; i <= n; ++i) {
    const double v = f(lo + i * p.step);
    p.samples[static_cast<std::size_t>(i)] = v;
    if (std::isfinite(v) && v > best_value) best_value = v, best = i;
  }
  if (best < 0) return std::nullopt;
  // Golden sections between the best sample's neighbours.
  double a = lo + std::max(0, best - 1) * p.step, b = lo + std::min(n, best + 1) * p.step;
  const double g = (std::sqrt(5.0) - 1) / 2;
  double x1 = b - g * (b - a), x2 = a + g * (b - a), f1 = f(x1), f2 = f(x2);
  for (int it = 0; it < kGoldenSections; ++it) {
    if (!(f1 >= f2)) {  // NaN at x1 moves the search away from it
      a = x1, x1 = x2, f1 = f2, x2 = a + g * (b - a), f2 = f(x2);
    } else {
      b = x2, x2 = x1, f2 = f1, x1 = b - g * (b - a), f1 = f(x1);
    }
  }
  if (const double x = (a + b) / 2, fx = f(x); std::isfinite(fx) && fx >= best_value)
    p.at = x, p.value = fx;
  else
    p.at = lo + best * p.step, p.value = best_value;
  return p;
}

std::optional<double> plateau_centre(double lo, double hi, const std::function<double(double)>& f, double tolerance) {
  const std::optional<Peak> peak = find_peak(lo, hi, f);
  if (!peak) return std::nullopt;
  const double threshold = peak->value - tolerance;
  auto near_peak = [&](double v) { return std::isfinite(v) && v >= threshold; };
  const auto n = static_cast<int>(peak->samples.size()) - 1;
  int first = -1, last = -1;
  for (int i = 0; i <= n; ++i)
    if (near_peak(peak->samples[static_cast<std::size_t>(i)])) {
      if (first < 0) first = i;
      last = i;
    }
  // Each end of the span is found by bisection between the grid's samples either side of
  // the threshold.
  auto edge = [&](double inside, double outside) {  // where f crosses the threshold
    for (int it = 0; it < kEdgeBisections; ++it) {
      const double mid = (inside + outside) / 2;
      (near_peak(f(mid)) ? inside : outside) = mid;
    }
    return (inside + outside) / 2;
  };
  // The refined peak may lie between samples that are all below the threshold.
  const double step = peak->step;
  double from = peak->at, to = peak->at;
  if (first >= 0) {
    from = std::min(from, peak->lo + first * step), to = std::max(to, peak->lo + last * step);
    if (first > 0) from = edge(from, peak->lo + (first - 1) * step);
    if (last < n) to = edge(to, peak->lo + (last + 1) * step);
  }
  return (from + to) / 2;
}

}  // namespace bodyspace::anthropometry
