#include "anthropometry/plane_slice.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace bodyspace::anthropometry {
namespace {

// Bins this wide along the normal: a MakeHuman triangle spans 1-2 cm, so a cut reads a few
// hundred triangles of the 26,756.
constexpr double kBinWidth = 0.005;

double cross(const Point2& o, const Point2& a, const Point2& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

std::uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}

// One triangle's segment of the cut: its two crossed edges and where the plane crosses them.
struct Segment {
  std::uint64_t edge[2];
  Point2 at[2];
  int next[2] = {-1, -1};  // the segment sharing edge[k], or -1 at a hole's rim
};

// Collects the segments where the plane at `level` crosses triangles: each triangle with
// corners on both sides gives one segment, between its two crossed edges.
class SegmentCollector {
 public:
  SegmentCollector(const mesh::Points& positions, const mesh::Triangles& triangles, const Eigen::VectorXd& height,
                   const PlaneFrame& frame, double level, std::vector<Segment>& segments)
      : positions_(positions), triangles_(triangles), height_(height), frame_(frame), level_(level), segments_(segments) {}

  void cross(int t) const {
    Segment s;
    int found = 0;
    for (int e = 0; e < 3; ++e) {
      const int a = triangles_(t, e), b = triangles_(t, (e + 1) % 3);
      // A vertex exactly on the plane counts as above it: no degenerate segments.
      if ((height_(a) >= level_) == (height_(b) >= level_)) continue;
      if (found < 2) {
        const double f = (level_ - height_(a)) / (height_(b) - height_(a));
        const Eigen::Vector3d p = positions_.row(a).transpose() + f * (positions_.row(b) - positions_.row(a)).transpose();
        s.edge[found] = edge_key(a, b);
        s.at[found] = frame_.project(p);
      }
      ++found;
    }
    if (found == 2) segments_.push_back(s);
  }

 private:
  const mesh::Points& positions_;
  const mesh::Triangles& triangles_;
  const Eigen::VectorXd& height_;
  const PlaneFrame& frame_;
  double level_;
  std::vector<Segment>& segments_;
};

// Every triangle: each vertex's side of the plane once, then only the triangles whose
// corners differ are crossed (a cut meets a few hundred of the 26,756).
void cross_every_triangle(const Eigen::VectorXd& height, const mesh::Triangles& triangles, double level,
                          const SegmentCollector& collect) {
  thread_local std::vector<std::uint8_t> above;
  above.resize(static_cast<std::size_t>(height.size()));
  for (Eigen::Index v = 0; v < height.size(); ++v) above[static_cast<std::size_t>(v)] = height(v) >= level ? 1 : 0;
  const int* tri = triangles.data();
  for (int t = 0; t < static_cast<int>(triangles.rows()); ++t) {
    const std::uint8_t a = above[static_cast<std::size_t>(tri[3 * t])], b = above[static_cast<std::size_t>(tri[3 * t + 1])],
                       c = above[static_cast<std::size_t>(tri[3 * t + 2])];
    if (a != b || b != c) collect.cross(t);
  }
}

// Links the segments through their shared edges (each edge has at most two triangles), by
// an open-addressing table of the edges seen once: a cut makes a few hundred segments, and
// sorting their ends cost more than the rest of the cut together.
void link_segments(std::vector<Segment>& segments) {
  std::size_t capacity = 64;
  while (capacity < 4 * segments.size()) capacity *= 2;
  thread_local std::vector<std::uint64_t> keys;
  thread_local std::vector<int> owner;
  keys.assign(capacity, ~std::uint64_t{0});
  owner.resize(capacity);
  for (std::size_t i = 0; i < segments.size(); ++i)
    for (int k = 0; k < 2; ++k) {
      const std::uint64_t key = segments[i].edge[k];
      std::size_t slot = (key * 0x9E3779B97F4A7C15ull) >> 40 & (capacity - 1);
      while (keys[slot] != ~std::uint64_t{0} && keys[slot] != key) slot = (slot + 1) & (capacity - 1);
      const int end = static_cast<int>(2 * i) + k;
      if (keys[slot] == key) {  // the edge's other triangle
        const int other = owner[slot];
        segments[i].next[k] = other / 2;
        segments[static_cast<std::size_t>(other / 2)].next[other % 2] = static_cast<int>(i);
      } else {
        keys[slot] = key;
        owner[slot] = end;
      }
    }
}

// Follows linked segments from segment `start`, entered through its end `enter`, until the
// chain closes or ends; marks them used and keeps the polyline when it has 3 points or more.
void walk_segments(const std::vector<Segment>& segments, int start, int enter, std::vector<char>& used, std::vector<Loop>& out) {
  Loop loop;
  int cur = start;
  std::uint64_t via = segments[static_cast<std::size_t>(start)].edge[enter];
  loop.push_back(segments[static_cast<std::size_t>(start)].at[enter]);
  while (cur >= 0 && !used[static_cast<std::size_t>(cur)]) {
    used[static_cast<std::size_t>(cur)] = 1;
    const Segment& s = segments[static_cast<std::size_t>(cur)];
    const int out_end = s.edge[0] == via ? 1 : 0;
    via = s.edge[out_end];
    cur = s.next[out_end];
    // A vertex on the plane gives each of its crossed edges the same point: keep one.
    if (cur != start && s.at[out_end] != loop.back()) loop.push_back(s.at[out_end]);
  }
  if (loop.size() >= 3) out.push_back(std::move(loop));
}

// The linked segments as loops: open chains first, from their free ends, so that none is
// split in two; then the closed ones.
std::vector<Loop> chain_segments(const std::vector<Segment>& segments) {
  std::vector<Loop> out;
  std::vector<char> used(segments.size(), 0);
  for (std::size_t i = 0; i < segments.size(); ++i)
    for (int k = 0; k < 2; ++k)
      if (!used[i] && segments[i].next[k] < 0) walk_segments(segments, static_cast<int>(i), k, used, out);
  for (std::size_t i = 0; i < segments.size(); ++i)
    if (!used[i]) walk_segments(segments, static_cast<int>(i), 0, used, out);
  return out;
}

}  // namespace

PlaneFrame PlaneFrame::horizontal() { return {Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ()}; }

PlaneFrame PlaneFrame::along(const Eigen::Vector3d& direction) {
  const Eigen::Vector3d n = direction.normalized();
  // u: +x with its part along the normal removed (or +z when the normal is nearly x).
  Eigen::Vector3d u = Eigen::Vector3d::UnitX() - n.x() * n;
  if (u.norm() < 0.3) u = Eigen::Vector3d::UnitZ() - n.z() * n;
  u.normalize();
  return {n, u, n.cross(u)};
}

PlaneSlicer::PlaneSlicer(const mesh::Points& positions, const mesh::Triangles& triangles, const PlaneFrame& frame)
    : positions_(positions), triangles_(triangles), frame_(frame), height_(positions * frame.normal) {
  if (height_.size() == 0) return;
  lowest_ = height_.minCoeff();
  highest_ = height_.maxCoeff();
}

void PlaneSlicer::bin() const {
  const mesh::Triangles& triangles = triangles_;
  bin_width_ = std::max(kBinWidth, (highest_ - lowest_) / 60000);  // a bin's index fits 16 bits
  const int bins = static_cast<int>((highest_ - lowest_) / bin_width_) + 1;
  const double per_bin = 1 / bin_width_;
  auto bin_of = [&](double h) { return std::min(static_cast<int>((h - lowest_) * per_bin), bins - 1); };  // h >= lowest_
  // Counting sort of the triangles into every bin their span touches (a first pass counts,
  // a second places; each triangle's bins are kept between them).
  std::vector<int> count(static_cast<std::size_t>(bins) + 1, 0);
  const Eigen::Index n = triangles.rows();
  std::vector<std::uint16_t> lo(static_cast<std::size_t>(n)), hi(static_cast<std::size_t>(n));
  // Each vertex's bin once; a triangle's bins are then the span of its three.
  thread_local std::vector<std::uint16_t> vertex_bin;
  vertex_bin.resize(static_cast<std::size_t>(height_.size()));
  for (Eigen::Index v = 0; v < height_.size(); ++v) vertex_bin[static_cast<std::size_t>(v)] = static_cast<std::uint16_t>(bin_of(height_(v)));
  const int* tri = triangles.data();
  for (Eigen::Index t = 0; t < n; ++t) {
    const int a = vertex_bin[static_cast<std::size_t>(tri[3 * t])], b = vertex_bin[static_cast<std::size_t>(tri[3 * t + 1])],
              c = vertex_bin[static_cast<std::size_t>(tri[3 * t + 2])];
    const int first = std::min(a, std::min(b, c)), last = std::max(a, std::max(b, c));
    lo[static_cast<std::size_t>(t)] = static_cast<std::uint16_t>(first);
    hi[static_cast<std::size_t>(t)] = static_cast<std::uint16_t>(last);
    for (int k = first; k <= last; ++k) ++count[static_cast<std::size_t>(k) + 1];
  }
  for (int b = 0; b < bins; ++b) count[static_cast<std::size_t>(b) + 1] += count[static_cast<std::size_t>(b)];
  bin_start_ = count;
  bin_triangles_.resize(static_cast<std::size_t>(count.back()));
  int* place = count.data();
  for (Eigen::Index t = 0; t < n; ++t)
    for (int k = lo[static_cast<std::size_t>(t)]; k <= hi[static_cast<std::size_t>(t)]; ++k)
      bin_triangles_[static_cast<std::size_t>(place[k]++)] = static_cast<int>(t);
}

const std::vector<Loop>& PlaneSlicer::loops(double level) const {
  // The midline's cut is asked for again and again (the cervicale, the suprasternale, the back
  // and crotch lengths): the last cut is kept.
  if (level == last_level_) return last_loops_;
  last_level_ = level;
  last_loops_ = cut(level);
  return last_loops_;
}

std::vector<Loop> PlaneSlicer::cut(double level) const {
  if (height_.size() == 0 || level < lowest_ || level > highest_) return {};
  thread_local std::vector<Segment> segments;  // scratch: a cut runs hundreds of times a body
  segments.clear();
  const SegmentCollector collect(positions_, triangles_, height_, frame_, level, segments);
  // The first cuts of a frame read every triangle; binning them pays from the third on (the
  // midline's and the shoulders' frames are cut once or twice a body, a girth's search dozens
  // of times).
  if (bin_start_.empty() && ++cuts_ < 3) {
    cross_every_triangle(height_, triangles_, level, collect);
  } else {
    if (bin_start_.empty()) bin();
    const int bins = static_cast<int>(bin_start_.size()) - 1;
    const int b = std::clamp(static_cast<int>((level - lowest_) / bin_width_), 0, bins - 1);
    for (int i = bin_start_[static_cast<std::size_t>(b)]; i < bin_start_[static_cast<std::size_t>(b) + 1]; ++i)
      collect.cross(bin_triangles_[static_cast<std::size_t>(i)]);
  }
  link_segments(segments);
  return chain_segments(segments);
}

bool encloses(const Loop& loop, const Point2& q) {
  bool in = false;
  for (std::size_t i = 0, j = loop.size() - 1; i < loop.size(); j = i++) {
    const Point2 &a = loop[i], &b = loop[j];
    if ((a.y() > q.y()) != (b.y() > q.y()) && q.x() < (b.x() - a.x()) * (q.y() - a.y()) / (b.y() - a.y()) + a.x()) in = !in;
  }
  return in;
}

double area(const Loop& loop) {
  double a = 0;
  for (std::size_t i = 0, j = loop.size() - 1; i < loop.size(); j = i++) a += loop[j].x() * loop[i].y() - loop[i].x() * loop[j].y();
  return std::abs(a) / 2;
}

const Loop* loop_around(const std::vector<Loop>& loops, const Point2& anchor) {
  const Loop* chosen = nullptr;
  double chosen_area = std::numeric_limits<double>::infinity();
  for (const Loop& loop : loops)
    if (encloses(loop, anchor))
      if (const double a = area(loop); a < chosen_area) chosen = &loop, chosen_area = a;
  if (chosen) return chosen;
  double nearest = std::numeric_limits<double>::infinity();
  for (const Loop& loop : loops)
    if (const double dist = distance_to_boundary(loop, anchor); dist < nearest) nearest = dist, chosen = &loop;
  return chosen;
}

double distance_to_boundary(const Loop& polygon, const Point2& q) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const Point2 d = polygon[i] - polygon[j];
    const double len2 = d.squaredNorm();
    const double s = len2 > 0 ? std::clamp((q - polygon[j]).dot(d) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (polygon[j] + s * d - q).norm());
  }
  return best;
}

Loop convex_hull(Loop pts) {
  std::sort(pts.begin(), pts.end(), [](const Point2& a, const Point2& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  if (pts.size() < 3) return pts;
  Loop hull(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {  // Andrew's monotone chain
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  hull.resize(k - 1);
  return hull;
}

double contour_length(const Loop& loop) {
  double length = 0;
  for (std::size_t i = 0, j = loop.size() - 1; i < loop.size(); j = i++) length += (loop[i] - loop[j]).norm();
  return length;
}

double tape_length(const Loop& loop) { return contour_length(convex_hull(loop)); }

}  // namespace bodyspace::anthropometry
