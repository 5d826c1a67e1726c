#include "anthropometry/profile.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bodyspace::anthropometry {
namespace {

struct Band {
  double v_low, v_high;
  Side side;
  double split_u;

  bool inside(const Point2& p) const {
    if (p.y() < v_low || p.y() > v_high) return false;
    if (side == Side::below_split) return p.x() < split_u;
    if (side == Side::above_split) return p.x() >= split_u;
    return true;
  }
  // Where the edge from `in` (inside) to `out` (outside) leaves the band.
  Point2 exit(const Point2& in, const Point2& out) const {
    double t = 1;
    auto cut = [&](double a, double b, double edge) {
      if (b != a) t = std::min(t, std::clamp((edge - a) / (b - a), 0.0, 1.0));
    };
    if (out.y() < v_low) cut(in.y(), out.y(), v_low);
    if (out.y() > v_high) cut(in.y(), out.y(), v_high);
    if (side == Side::below_split && out.x() >= split_u) cut(in.x(), out.x(), split_u);
    if (side == Side::above_split && out.x() < split_u) cut(in.x(), out.x(), split_u);
    return in + t * (out - in);
  }
};

double polyline_length(const Loop& arc) {
  double length = 0;
  for (std::size_t i = 1; i < arc.size(); ++i) length += (arc[i] - arc[i - 1]).norm();
  return length;
}

}  // namespace

Loop band_arc(const Loop& loop, double v_low, double v_high, Side side, double split_u) {
  const Band band{v_low, v_high, side, split_u};
  const int n = static_cast<int>(loop.size());
  int start = -1;
  for (int i = 0; i < n && start < 0; ++i)
    if (!band.inside(loop[static_cast<std::size_t>(i)])) start = i;
  if (start < 0) {  // the whole loop is in the band
    Loop all = loop;
    if (!all.empty()) all.push_back(all.front());
    return all;
  }
  Loop best, run;
  double best_length = -1;
  auto at = [&](int i) -> const Point2& { return loop[static_cast<std::size_t>(((i % n) + n) % n)]; };
  for (int k = 1; k <= n; ++k) {
    const Point2& prev = at(start + k - 1);
    const Point2& cur = at(start + k);
    const bool in = band.inside(cur);
    if (in && !band.inside(prev)) run = {band.exit(cur, prev)};
    if (in) run.push_back(cur);
    if (in && !band.inside(at(start + k + 1))) {
      run.push_back(band.exit(cur, at(start + k + 1)));
      if (const double l = polyline_length(run); l > best_length) best_length = l, best = run;
      run.clear();
    }
  }
  return best;
}

std::optional<Point2> sharpest_bend(const Loop& arc, const Point2& apex, double smoothing, bool or_least_against) {
  // Resample every h metres of arc.
  const double h = smoothing / 4;
  std::vector<double> at(arc.size(), 0);
  for (std::size_t i = 1; i < arc.size(); ++i) at[i] = at[i - 1] + (arc[i] - arc[i - 1]).norm();
  const double length = at.back();
  const int n = static_cast<int>(length / h) + 1;
  const int margin = 12;  // three sigmas of smoothing: the ends' curvature is not the curve's
  if (n < 2 * margin + 3) return std::nullopt;
  std::vector<Point2> even(static_cast<std::size_t>(n));
  std::size_t seg = 1;
  for (int k = 0; k < n; ++k) {
    const double s = k * h;
    while (seg + 1 < arc.size() && at[seg] < s) ++seg;
    const double span = at[seg] - at[seg - 1];
    const double f = span > 0 ? std::clamp((s - at[seg - 1]) / span, 0.0, 1.0) : 0.0;
    even[static_cast<std::size_t>(k)] = arc[seg - 1] + f * (arc[seg] - arc[seg - 1]);
  }
  // Gaussian smoothing, sigma = 4 samples (the kernel truncated and renormalised at the ends).
  std::vector<Point2> smooth(even.size());
  for (int k = 0; k < n; ++k) {
    Point2 sum = Point2::Zero();
    double w = 0;
    for (int j = std::max(0, k - margin); j <= std::min(n - 1, k + margin); ++j) {
      const double wj = std::exp(-0.5 * (j - k) * (j - k) / 16.0);
      sum += wj * even[static_cast<std::size_t>(j)], w += wj;
    }
    smooth[static_cast<std::size_t>(k)] = sum / w;
  }
  // Signed turning per sample, positive where the curve turns around a tip along apex.
  std::vector<double> score(static_cast<std::size_t>(n), -std::numeric_limits<double>::infinity());
  for (int k = margin; k < n - margin; ++k) {
    const int before = k - 2, after = k + 2;
    const Point2 a = smooth[static_cast<std::size_t>(k)] - smooth[static_cast<std::size_t>(before)];
    const Point2 b = smooth[static_cast<std::size_t>(after)] - smooth[static_cast<std::size_t>(k)];
    const double turn = std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b));  // left turn > 0
    const Point2 tangent = (a + b).normalized();
    const Point2 left(-tangent.y(), tangent.x());
    // A left turn bends towards `left`; the tip then points the other way.
    score[static_cast<std::size_t>(k)] = -turn * left.dot(apex.normalized());
  }
  const auto best = static_cast<int>(std::max_element(score.begin(), score.end()) - score.begin());
  if (!(score[static_cast<std::size_t>(best)] > 0) && !or_least_against) return std::nullopt;
  double offset = 0;
  if (best > margin && best < n - margin - 1) {
    const int left = best - 1, right = best + 1;
    const double l = score[static_cast<std::size_t>(left)], c = score[static_cast<std::size_t>(best)],
                 r = score[static_cast<std::size_t>(right)];
    if (const double d = l - 2 * c + r; d < 0) offset = std::clamp(0.5 * (l - r) / d, -0.5, 0.5);
  }
  const double s = (best + offset) * h;
  seg = 1;
  while (seg + 1 < arc.size() && at[seg] < s) ++seg;
  const double span = at[seg] - at[seg - 1];
  const double f = span > 0 ? std::clamp((s - at[seg - 1]) / span, 0.0, 1.0) : 0.0;
  return arc[seg - 1] + f * (arc[seg] - arc[seg - 1]);
}

double arc_length(const Loop& arc, bool tape) {
  if (arc.size() < 2) return 0;
  if (!tape) return polyline_length(arc);
  // A tape laid over the arc: the hull of its points, less the chord that closes it.
  return contour_length(convex_hull(arc)) - (arc.back() - arc.front()).norm();
}

Loop loop_run(const Loop& loop, int from, int to) {
  Loop out;
  const int n = static_cast<int>(loop.size());
  if (n == 0) return out;
  for (int i = from;; i = (i + 1) % n) {
    out.push_back(loop[static_cast<std::size_t>(i)]);
    if (i == to) break;
  }
  return out;
}

}  // namespace bodyspace::anthropometry
