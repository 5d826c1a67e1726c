#include "body/circumference.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <unordered_map>

#include "common/errors.h"

namespace bodyspace::body {
namespace {

using Point2 = Eigen::Vector2d;  // (x, z): the horizontal plane

// One segment of the slice per triangle that crosses the plane, as the two crossed edges
// (each edge named by its vertex pair, so that segments chain through shared edges).
struct Crossing {
  std::uint64_t edge[2];
  Point2 at[2];
};

std::uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
}

std::vector<std::vector<Point2>> slice_loops(const mesh::Points& p, const mesh::Triangles& tris, double y) {
  // Vertices exactly on the plane would make degenerate crossings; nudge the plane instead.
  auto side = [&](int v) { return p(v, 1) >= y; };
  std::vector<Crossing> crossings;
  for (Eigen::Index t = 0; t < tris.rows(); ++t) {
    Crossing c{};
    int found = 0;
    for (int e = 0; e < 3; ++e) {
      const int a = tris(t, e), b = tris(t, (e + 1) % 3);
      if (side(a) == side(b)) continue;
      const double s = (y - p(a, 1)) / (p(b, 1) - p(a, 1));
      if (found < 2) {
        c.edge[found] = edge_key(a, b);
        c.at[found] = Point2(p(a, 0) + s * (p(b, 0) - p(a, 0)), p(a, 2) + s * (p(b, 2) - p(a, 2)));
      }
      ++found;
    }
    if (found == 2) crossings.push_back(c);
  }
  // Chain: each crossed edge is shared by (at most) two segments.
  std::unordered_map<std::uint64_t, std::vector<int>> by_edge;
  for (int i = 0; i < static_cast<int>(crossings.size()); ++i)
    for (int e = 0; e < 2; ++e) by_edge[crossings[static_cast<size_t>(i)].edge[e]].push_back(i);
  std::vector<char> used(crossings.size(), 0);
  std::vector<std::vector<Point2>> loops;
  for (size_t start = 0; start < crossings.size(); ++start) {
    if (used[start]) continue;
    std::vector<Point2> loop;
    int cur = static_cast<int>(start);
    std::uint64_t via = crossings[start].edge[0];
    while (cur >= 0 && !used[static_cast<size_t>(cur)]) {
      used[static_cast<size_t>(cur)] = 1;
      const Crossing& c = crossings[static_cast<size_t>(cur)];
      const int out = c.edge[0] == via ? 1 : 0;
      loop.push_back(c.at[out]);
      via = c.edge[out];
      int next = -1;
      for (int n : by_edge[via])
        if (!used[static_cast<size_t>(n)]) next = n;
      cur = next;
    }
    if (loop.size() >= 3) loops.push_back(std::move(loop));
  }
  return loops;
}

double cross(const Point2& o, const Point2& a, const Point2& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

double hull_perimeter(std::vector<Point2> pts) {
  std::sort(pts.begin(), pts.end(), [](const Point2& a, const Point2& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  std::vector<Point2> hull(2 * pts.size());
  size_t k = 0;
  for (size_t i = 0; i < pts.size(); ++i) {  // Andrew's monotone chain
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  for (size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  double perimeter = 0;
  for (size_t i = 1; i < k; ++i) perimeter += (hull[i] - hull[i - 1]).norm();
  return perimeter;
}

bool contains(const std::vector<Point2>& loop, const Point2& q) {
  bool in = false;
  for (size_t i = 0, j = loop.size() - 1; i < loop.size(); j = i++) {
    const Point2 &a = loop[i], &b = loop[j];
    if ((a.y() > q.y()) != (b.y() > q.y()) && q.x() < (b.x() - a.x()) * (q.y() - a.y()) / (b.y() - a.y()) + a.x()) in = !in;
  }
  return in;
}

double distance_to(const std::vector<Point2>& loop, const Point2& q) {
  double best = std::numeric_limits<double>::infinity();
  for (size_t i = 0, j = loop.size() - 1; i < loop.size(); j = i++) {
    const Point2 d = loop[i] - loop[j];
    const double len2 = d.squaredNorm();
    const double s = len2 > 0 ? std::clamp((q - loop[j]).dot(d) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (loop[j] + s * d - q).norm());
  }
  return best;
}

double loop_area(const std::vector<Point2>& loop) {
  double a = 0;
  for (size_t i = 0, j = loop.size() - 1; i < loop.size(); j = i++) a += loop[j].x() * loop[i].y() - loop[i].x() * loop[j].y();
  return std::abs(a) / 2;
}

}  // namespace

const std::vector<GirthDefinition>& girth_definitions() {
  static const std::vector<GirthDefinition> defs = {
      {"neck", {"neck_side_l", "neck_side_r"}, {"neck_side_l", "neck_side_r"}, "at the sides of the neck"},
      {"chest", {"thelion_l", "thelion_r"}, {"thelion_l", "thelion_r", "scapula_inferior_l", "scapula_inferior_r"},
       "at the level of the nipples (bust)"},
      {"waist", {"navel", "waist_back"}, {"navel", "waist_back"}, "between the navel and the small of the back"},
      {"hip", {"buttock_l", "buttock_r"}, {"buttock_l", "buttock_r", "asis_l", "asis_r"}, "at the fullest part of the buttocks"},
      {"thigh", {"gluteal_fold_l"}, {"thigh_front_l", "thigh_back_l"}, "left thigh, just below the gluteal fold"},
      {"calf", {"calf_l"}, {"calf_l"}, "left calf, at its fullest"},
  };
  return defs;
}

double circumference(const mesh::Points& positions, const mesh::Triangles& triangles, const std::vector<Landmark>& landmarks,
                     const std::string& name) {
  const auto& defs = girth_definitions();
  const auto def = std::find_if(defs.begin(), defs.end(), [&](const GirthDefinition& d) { return d.name == name; });
  if (def == defs.end()) {
    std::string known;
    for (const auto& d : defs) known += (known.empty() ? "" : ", ") + d.name;
    throw_usage("no girth named '" + name + "' (known: " + known + ")");
  }
  std::map<std::string, int> vertex;
  for (const auto& l : landmarks) vertex[l.name] = l.vertex;
  auto mean_of = [&](const std::vector<std::string>& names) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (const auto& n : names) {
      const auto it = vertex.find(n);
      if (it == vertex.end() || it->second < 0 || it->second >= positions.rows())
        throw Error(ErrorKind::data, "girth '" + name + "' needs the landmark '" + n + "', which the template lacks");
      sum += positions.row(it->second).transpose();
    }
    return Eigen::Vector3d(sum / static_cast<double>(names.size()));
  };
  const double y = mean_of(def->level).y();
  const Eigen::Vector3d a = mean_of(def->anchor);
  const Point2 anchor(a.x(), a.z());
  const auto loops = slice_loops(positions, triangles, y);
  // The loop around the anchor (the smallest, where loops nest); else the nearest one.
  const std::vector<Point2>* chosen = nullptr;
  double chosen_area = std::numeric_limits<double>::infinity(), nearest = std::numeric_limits<double>::infinity();
  for (const auto& loop : loops)
    if (contains(loop, anchor) && loop_area(loop) < chosen_area) chosen = &loop, chosen_area = loop_area(loop);
  if (!chosen)
    for (const auto& loop : loops)
      if (const double d = distance_to(loop, anchor); d < nearest) chosen = &loop, nearest = d;
  if (!chosen) throw Error(ErrorKind::data, "girth '" + name + "': the slice at y = " + std::to_string(y) + " m misses the body");
  return hull_perimeter(*chosen);
}

}  // namespace bodyspace::body
