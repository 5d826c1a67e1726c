#include "anthropometry/measurer.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <set>

#include "anthropometry/extremum_search.h"
#include "anthropometry/plane_slice.h"
#include "anthropometry/profile.h"
#include "common/errors.h"
#include "common/text.h"

namespace bodyspace::anthropometry {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Extremes are searched by anthropometry/extremum_search.h; profiles (the underbust's fold)
// are sampled at kProfileStep.
constexpr double kProfileStep = 0.004;
constexpr double kGirthPlateau = 0.001;  // narrowest and widest: within 1 mm of the extreme girth
constexpr double kReachPlateau = 0.001;  // front- and back-most: within 1 mm of the extreme reach

PlaneFrame sagittal() { return {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitY()}; }
PlaneFrame coronal() { return {Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()}; }

Point2 centroid(const Loop& loop) {
  Point2 sum = Point2::Zero();
  for (const Point2& p : loop) sum += p;
  return sum / static_cast<double>(loop.size());
}

struct GirthTaken {
  double value = kNaN;
  Eigen::Vector3d level_point;
  Polyline path;
};

// The work of measuring one body: its joints, points and cuts, each found once.
class BodyMeasuring {
 public:
  BodyMeasuring(const Measurer& m, const PointCatalog& catalog, const mesh::Points& p) : m_(m), catalog_(catalog), p_(p) {
    floor_ = p.col(1).minCoeff();
  }

  Traced take(const MeasurementDefinition& d) {
    try {
      return take_unchecked(d);
    } catch (const Error& e) {
      if (e.kind() != ErrorKind::data) throw;
      throw Error(ErrorKind::data, "measurement '" + d.name + "': " + e.message());
    }
  }

 private:
  Traced take_unchecked(const MeasurementDefinition& d) {
    Traced t;
    switch (d.kind) {
      case MeasurementKind::height: {
        const Eigen::Vector3d q = point(d.point.expression);
        t.value = q.y() + d.point.offset - floor_;
        // A height rod from the floor, with its arm out to the point.
        const Eigen::Vector3d foot(q.x(), floor_, q.z()), top(q.x(), q.y() + d.point.offset, q.z());
        t.paths.push_back({foot, top});
        break;
      }
      case MeasurementKind::distance:
      case MeasurementKind::path: {
        Polyline line;
        for (const PointRef& r : d.through) line.push_back(point(r.expression));
        t.value = 0;
        for (std::size_t i = 1; i < line.size(); ++i) t.value += (line[i] - line[i - 1]).norm();
        t.paths.push_back(std::move(line));
        break;
      }
      case MeasurementKind::girth: {
        const GirthTaken& g = girth(d);
        t.value = g.value;
        t.paths.push_back(g.path);
        break;
      }
      case MeasurementKind::arc: t = arc(d); break;
      case MeasurementKind::back_width: t = back_width(d); break;
    }
    return t;
  }

  // --- points --------------------------------------------------------------------------

  const std::map<std::string, Eigen::Vector3d>& joints() {
    if (joints_.empty()) joints_ = m_.joints().apply(p_);
    return joints_;
  }

  Eigen::Vector3d joint(const std::string& written) { return joint(written, joint_key(written)); }

  Eigen::Vector3d joint(const std::string& written, const std::string& key) {
    const auto it = joints().find(key);
    if (it == joints().end()) throw Error(ErrorKind::data, "the skeleton has no joint '" + written + "'");
    return it->second;
  }

  Eigen::Vector3d landmark(const std::string& name) {
    for (const auto& l : m_.landmarks())
      if (l.name == name && l.vertex >= 0 && l.vertex < p_.rows()) return p_.row(l.vertex).transpose();
    throw Error(ErrorKind::data, "needs the landmark '" + name + "', which the template lacks");
  }

  // The mean of each(i) over the list's i = 0 .. count - 1, summed in the list's order.
  template <typename F>
  static Eigen::Vector3d mean_of(std::size_t count, F each) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < count; ++i) sum += each(i);
    return sum / static_cast<double>(count);
  }

  // An expression of the point language (anthropometry/point_language.h): the set's own
  // expressions were parsed when the Measurer was made.
  Eigen::Vector3d point(const std::string& e) {
    if (const ParsedPoint* parsed = catalog_.find(e)) return point(*parsed);
    return point(parse_point(e));
  }

  // Each point is found once a body; one that needs itself (through points: or level:) is an
  // error rather than a loop.
  Eigen::Vector3d point(const ParsedPoint& parsed) {
    const std::string& e = parsed.expression;
    if (const auto it = points_.find(e); it != points_.end()) return it->second;
    if (!visiting_.insert(e).second) throw Error(ErrorKind::data, "point '" + e + "' depends on itself");
    Eigen::Vector3d q = find_point(parsed);
    visiting_.erase(e);
    points_[e] = q;
    return q;
  }

  Eigen::Vector3d find_point(const ParsedPoint& e) {
    const auto& names = e.names;
    switch (e.kind) {
      case PointKind::joint: return joint(names[0], e.joint_keys[0]);
      case PointKind::joints: return mean_of(names.size(), [&](std::size_t i) { return joint(names[i], e.joint_keys[i]); });
      case PointKind::landmarks: return mean_of(names.size(), [&](std::size_t i) { return landmark(names[i]); });
      case PointKind::points: return mean_of(names.size(), [&](std::size_t i) { return point(names[i]); });
      case PointKind::level: return girth(find_definition(m_.definitions(), names[0])).level_point;
      case PointKind::top_of_head: {
        Eigen::Index top = 0;
        p_.col(1).maxCoeff(&top);
        return p_.row(top).transpose();
      }
      case PointKind::crotch: return crotch();
      case PointKind::midline: return midline();
      case PointKind::axilla: return axilla(e.side);
      case PointKind::acromion: return acromion(e.side);
      case PointKind::cervicale: return midline_corner(false);
      case PointKind::suprasternale: return midline_corner(true);
      case PointKind::unknown: break;
    }
    throw Error(ErrorKind::data, "unknown point '" + e.expression + "'");
  }

  // --- cuts ----------------------------------------------------------------------------

  const PlaneSlicer& slicer(const PlaneFrame& f) {
    for (const auto& s : slicers_)
      if ((s->frame().normal - f.normal).norm() < 1e-12) return *s;
    slicers_.push_back(std::make_unique<PlaneSlicer>(p_, m_.triangles(), f));
    return *slicers_.back();
  }

  // The point of the part's axis (a polyline of points) at a level of the frame; beyond its
  // ends, the nearer end.
  Eigen::Vector3d axis_at(const std::vector<Eigen::Vector3d>& axis, const PlaneFrame& f, double level) {
    for (std::size_t i = 1; i < axis.size(); ++i) {
      const double a = f.level_of(axis[i - 1]), b = f.level_of(axis[i]);
      if ((level - a) * (level - b) <= 0 && a != b) return axis[i - 1] + (level - a) / (b - a) * (axis[i] - axis[i - 1]);
    }
    const double first = std::abs(f.level_of(axis.front()) - level), last = std::abs(f.level_of(axis.back()) - level);
    return first <= last ? axis.front() : axis.back();
  }

  std::vector<Eigen::Vector3d> axis_points(const std::vector<PointRef>& part) {
    std::vector<Eigen::Vector3d> out;
    out.reserve(part.size());
    for (const PointRef& r : part) out.push_back(point(r.expression));
    return out;
  }

  // The loop around the axis at a level, or nothing when the cut misses the body.
  std::optional<Loop> cut(const PlaneSlicer& s, double level, const std::vector<Eigen::Vector3d>& axis) {
    const auto& loops = s.loops(level);
    const Loop* l = loop_around(loops, s.frame().project(axis_at(axis, s.frame(), level)));
    if (!l) return std::nullopt;
    return *l;
  }

  double level(const PointRef& r, const PlaneFrame& f) { return f.level_of(point(r.expression)) + r.offset; }

  // The highest level in [lo, hi] at which the two axes lie in different loops (legs apart,
  // an arm clear of the trunk), to 0.05 mm.
  double split_level(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b, double lo, double hi,
                     const std::string& what) {
    const PlaneSlicer& s = slicer(PlaneFrame::horizontal());
    auto apart = [&](double y) {
      const auto& loops = s.loops(y);
      const Loop* la = loop_around(loops, s.frame().project(axis_at(a, s.frame(), y)));
      const Loop* lb = loop_around(loops, s.frame().project(axis_at(b, s.frame(), y)));
      return la != lb;
    };
    if (!apart(lo)) throw Error(ErrorKind::data, what + ": the parts are joined even at y = " + std::to_string(lo) + " m");
    if (apart(hi)) throw Error(ErrorKind::data, what + ": the parts are apart even at y = " + std::to_string(hi) + " m");
    while (hi - lo > 5e-5) {
      const double mid = (lo + hi) / 2;
      (apart(mid) ? lo : hi) = mid;
    }
    return lo;
  }

  // The skin's centroid (each triangle by its area): on the body's plane of symmetry, and
  // where vertices slide along the skin it does not move (the midline's profile changes fast
  // to either side of it, in the cleft of the buttocks and at the crotch).
  Eigen::Vector3d midline() {
    const mesh::Triangles& t = m_.triangles();
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double total = 0;
    for (Eigen::Index i = 0; i < t.rows(); ++i) {
      const Eigen::Vector3d a = p_.row(t(i, 0)), b = p_.row(t(i, 1)), c = p_.row(t(i, 2));
      const double w = (b - a).cross(c - a).norm();
      sum += w * (a + b + c), total += 3 * w;
    }
    return sum / total;
  }

  Eigen::Vector3d crotch() {
    const std::vector<Eigen::Vector3d> left = {joint("upperleg01.L:head"), joint("lowerleg01.L:head")};
    const std::vector<Eigen::Vector3d> right = {joint("upperleg01.R:head"), joint("lowerleg01.R:head")};
    const double knees = (left[1].y() + right[1].y()) / 2, hips = (left[0].y() + right[0].y()) / 2;
    const double y = split_level(left, right, knees, hips + 0.1, "the crotch");
    const PlaneFrame f = PlaneFrame::horizontal();
    return (axis_at(left, f, y) + axis_at(right, f, y)) / 2;
  }

  Eigen::Vector3d axilla(const std::string& side) {
    const std::vector<Eigen::Vector3d> arm = {joint("upperarm01." + side + ":head"), joint("lowerarm01." + side + ":head")};
    const std::vector<Eigen::Vector3d> trunk = {joint("spine01:head"), joint("spine05:head")};
    const double y = split_level(arm, trunk, arm[1].y(), arm[0].y() + 0.02, "the armpit");
    return axis_at(arm, PlaneFrame::horizontal(), y);
  }

  // The top of the shoulder above its joint: in the coronal cut through the shoulder joint,
  // the highest point of the outline straight above the joint. (The outline's corner would
  // be the bony acromion's place, but an arm held out slopes on from the shoulder with
  // hardly a corner; above the joint, the height is the skin's.)
  Eigen::Vector3d acromion(const std::string& side) {
    const Eigen::Vector3d shoulder = joint("upperarm01." + side + ":head");
    const PlaneFrame f = coronal();
    const PlaneSlicer& s = slicer(f);
    const double z = f.level_of(shoulder);
    const auto l = cut(s, z, {joint("spine01:head"), joint("neck01:head")});
    if (!l) throw Error(ErrorKind::data, "the shoulder's coronal cut misses the body");
    const Point2 j = f.project(shoulder);
    double top = -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0, k = l->size() - 1; i < l->size(); k = i++) {
      const Point2 &a = (*l)[i], &b = (*l)[k];
      if ((a.x() - j.x()) * (b.x() - j.x()) > 0 || a.x() == b.x()) continue;
      top = std::max(top, a.y() + (j.x() - a.x()) / (b.x() - a.x()) * (b.y() - a.y()));
    }
    if (!(top > j.y())) throw Error(ErrorKind::data, "the shoulder's outline passes nowhere above its joint");
    return f.lift(Point2(j.x(), top), z);
  }

  // On the midline's sagittal cut, where the profile turns from the trunk to the neck:
  // - the cervicale: the back's profile rises from the upper back's hump (its most backward
  //   point) to the neck's hollow (its most forward); the cervicale is where it has come four
  //   fifths of the way forward, where the back's slope turns up into the nape (at 0.864 of
  //   stature on average, as ANSUR II's cervicale heights are: a third of the way, as it was,
  //   put it 6 cm lower, below the acromion);
  // - the suprasternale: the front's profile falls back from the chest to the front of the
  //   neck (its most backward point below the chin); the notch is where it has come two
  //   thirds of the way back.
  // The extremes' depths hardly move with the points a cut falls on, and the profile is
  // steep where it crosses between them, so the level is well set by the skin's shape.
  Eigen::Vector3d midline_corner(bool front) {
    const Eigen::Vector3d neck = joint("neck01:head"), top = joint("neck03:head");
    const double shoulders = (joint("upperarm01.L:head").y() + joint("upperarm01.R:head").y()) / 2;
    const PlaneFrame f = sagittal();
    const PlaneSlicer& s = slicer(f);
    const double x = f.level_of(point("midline"));
    const auto l = cut(s, x, {neck, top});
    if (!l) throw Error(ErrorKind::data, "the midline's cut misses the body");
    const Point2 anchor = f.project(neck);
    const Loop arc = band_arc(*l, shoulders - 0.06, top.y(), front ? Side::above_split : Side::below_split, anchor.x());
    if (arc.size() < 4) throw Error(ErrorKind::data, "the midline's profile is missing about the neck");
    // Indices of the extremes: (back) the hump below the neck joint, the hollow above it less
    // 2 cm; (front) the neck's most backward point, and the arc's low end on the chest.
    auto extreme = [&](double lo, double hi, bool most_forward) {
      int best = -1;
      for (int i = 0; i < static_cast<int>(arc.size()); ++i) {
        const Point2& q = arc[static_cast<std::size_t>(i)];
        if (q.y() < lo || q.y() > hi) continue;
        if (best < 0 || (most_forward ? q.x() > arc[static_cast<std::size_t>(best)].x() : q.x() < arc[static_cast<std::size_t>(best)].x())) best = i;
      }
      return best;
    };
    int from = -1, to = -1;
    double fraction = 4.0 / 5;
    if (front) {
      to = extreme(shoulders - 0.02, top.y(), false);  // the front of the neck, most backward
      from = extreme(shoulders - 0.06, shoulders - 0.05, true);
      fraction = 2.0 / 3;
    } else {
      from = extreme(shoulders - 0.06, neck.y(), false);   // the hump
      to = extreme(neck.y() - 0.02, top.y(), true);        // the hollow
    }
    if (from < 0 || to < 0) throw Error(ErrorKind::data, "the midline's profile is missing about the neck");
    const double target = arc[static_cast<std::size_t>(from)].x() + fraction * (arc[static_cast<std::size_t>(to)].x() - arc[static_cast<std::size_t>(from)].x());
    const int step = to > from ? 1 : -1;
    for (int i = from; i != to; i += step) {
      const Point2& a = arc[static_cast<std::size_t>(i)];
      const int j = i + step;
      const Point2& b = arc[static_cast<std::size_t>(j)];
      if ((a.x() - target) * (b.x() - target) <= 0 && a.x() != b.x()) return f.lift(a + (target - a.x()) / (b.x() - a.x()) * (b - a), x);
    }
    throw Error(ErrorKind::data, std::string("the ") + (front ? "front" : "back") + " of the neck shows no turn");
  }

  // --- measurements --------------------------------------------------------------------

  PlaneFrame frame_of(const MeasurementDefinition& d, const std::vector<Eigen::Vector3d>& axis) {
    switch (d.plane) {
      case PlaneKind::horizontal: return PlaneFrame::horizontal();
      case PlaneKind::perpendicular: return PlaneFrame::along(axis[1] - axis[0]);
      case PlaneKind::through: {
        const Eigen::Vector3d a = point(d.through[0].expression), b = point(d.through[1].expression);
        Eigen::Vector3d n = (b - a).cross(Eigen::Vector3d::UnitX());
        if (n.norm() < 1e-9) throw Error(ErrorKind::data, "the plane's two points lie on one x line");
        if (n.y() < 0) n = -n;
        return PlaneFrame::along(n);
      }
    }
    return PlaneFrame::horizontal();
  }

  double level_for(const MeasurementDefinition& d, const PlaneSlicer& s, const std::vector<Eigen::Vector3d>& axis) {
    const PlaneFrame& f = s.frame();
    if (d.plane == PlaneKind::through) return f.level_of(point(d.through[0].expression));
    const LevelSpec& l = d.level;
    if (l.rule == LevelRule::at) return level(l.at, f);
    const double lo = level(l.from, f), hi = level(l.to, f);
    if (l.rule == LevelRule::midway) return (lo + hi) / 2;
    auto girth_at = [&](double y) {
      const auto c = cut(s, y, axis);
      return c ? (d.tape ? tape_length(*c) : contour_length(*c)) : kNaN;
    };
    auto front_at = [&](double y) {  // how far forward (+v) the loop reaches
      const auto c = cut(s, y, axis);
      if (!c) return kNaN;
      double m = -std::numeric_limits<double>::infinity();
      for (const Point2& q : *c) m = std::max(m, q.y());
      return m;
    };
    std::optional<double> found;
    switch (l.rule) {
      case LevelRule::narrowest: found = plateau_centre(lo, hi, [&](double y) { return -girth_at(y); }, kGirthPlateau); break;
      case LevelRule::widest: found = plateau_centre(lo, hi, girth_at, kGirthPlateau); break;
      case LevelRule::front_most: found = plateau_centre(lo, hi, front_at, kReachPlateau); break;
      case LevelRule::back_most:
        found = plateau_centre(lo, hi, [&](double y) {
          const auto c = cut(s, y, axis);
          if (!c) return kNaN;
          double m = std::numeric_limits<double>::infinity();
          for (const Point2& q : *c) m = std::min(m, q.y());
          return -m;
        }, kReachPlateau);
        break;
      case LevelRule::fold_below: {
        // The profile of the front (how far forward, by level) from lo up to hi, and its notch.
        Loop profile;
        const double a = std::min(lo, hi), b = std::max(lo, hi);
        const int n = std::max(4, static_cast<int>(std::ceil((b - a) / kProfileStep)));
        for (int i = 0; i <= n; ++i)
          if (const double y = a + (b - a) * i / n, z = front_at(y); std::isfinite(z)) profile.emplace_back(z, y);
        if (const auto c = sharpest_bend(profile, Point2(-1, 0), 0.02, /*or_least_against=*/true)) found = c->y();
        break;
      }
      case LevelRule::at:
      case LevelRule::midway: break;
    }
    if (!found) throw Error(ErrorKind::data, "no level between the window's ends meets the body");
    return *found;
  }

  const GirthTaken& girth(const MeasurementDefinition& d) {
    if (const auto it = girths_.find(d.name); it != girths_.end()) return it->second;
    if (d.kind != MeasurementKind::girth) throw Error(ErrorKind::data, "'" + d.name + "' is not a girth and has no level");
    if (!visiting_.insert("girth " + d.name).second) throw Error(ErrorKind::data, "the level of '" + d.name + "' depends on itself");
    const auto axis = axis_points(d.part);
    const PlaneSlicer& s = slicer(frame_of(d, axis));
    const double at = level_for(d, s, axis);
    const auto c = cut(s, at, axis);
    if (!c) throw Error(ErrorKind::data, "the cut at level " + std::to_string(at) + " m misses the body");
    GirthTaken g;
    const Loop shown = d.tape ? convex_hull(*c) : *c;
    g.value = contour_length(shown);
    g.level_point = s.frame().lift(centroid(*c), at);
    for (const Point2& q : shown) g.path.push_back(s.frame().lift(q, at));
    g.path.push_back(g.path.front());
    visiting_.erase("girth " + d.name);
    return girths_[d.name] = std::move(g);
  }

  Traced arc(const MeasurementDefinition& d) {
    const PlaneFrame f = sagittal();
    const PlaneSlicer& s = slicer(f);
    const double x = level(d.plane_at, f);
    const auto axis = axis_points(d.part);
    Eigen::Vector3d mid = Eigen::Vector3d::Zero();
    for (const auto& q : axis) mid += q;
    mid /= static_cast<double>(axis.size());
    const double a = point(d.level.from.expression).y() + d.level.from.offset, b = point(d.level.to.expression).y() + d.level.to.offset;
    const Side side = d.side == "back" ? Side::below_split : d.side == "front" ? Side::above_split : Side::all;
    const auto& loops = s.loops(x);
    const Loop* l = loop_around(loops, f.project(mid));
    if (!l) throw Error(ErrorKind::data, "the midline's cut misses the body");
    const Loop run = band_arc(*l, std::min(a, b), std::max(a, b), side, f.project(mid).x());
    if (run.size() < 2) throw Error(ErrorKind::data, "the midline's profile has nothing between the two levels");
    // A tape spans the cleft of the buttocks (the arc's hull, open between its ends); a contour
    // follows the profile.
    Traced t;
    t.value = arc_length(run, d.tape);
    Polyline path;
    for (const Point2& q : d.tape ? tape_path(run) : run) path.push_back(f.lift(q, x));
    t.paths.push_back(std::move(path));
    return t;
  }

  // What a tape laid over an open arc touches: its hull, without the closing chord, from one
  // end to the other.
  static Loop tape_path(const Loop& run) {
    Loop hull = convex_hull(run);
    auto nearest = [&](const Point2& q) {
      int best = 0;
      for (int i = 1; i < static_cast<int>(hull.size()); ++i)
        if ((hull[static_cast<std::size_t>(i)] - q).norm() < (hull[static_cast<std::size_t>(best)] - q).norm()) best = i;
      return best;
    };
    const int a = nearest(run.front()), b = nearest(run.back());
    Loop one = loop_run(hull, a, b), other = loop_run(hull, b, a);
    // The chord is a single edge of the hull; the path is the other way round.
    return one.size() >= other.size() ? one : other;
  }

  Traced back_width(const MeasurementDefinition& d) {
    const PlaneFrame f = PlaneFrame::horizontal();
    const PlaneSlicer& s = slicer(f);
    const auto axis = axis_points(d.part);
    const double at = level(d.level.at, f);
    const auto l = cut(s, at, axis);
    if (!l) throw Error(ErrorKind::data, "the cut at level " + std::to_string(at) + " m misses the body");
    const Point2 anchor = f.project(axis_at(axis, f, at));
    // The folds: the loop's deepest points under its hull (a tape laid across the back spans
    // them), out towards the arms (the spine's groove, by the midline, is no fold).
    const Loop hull = convex_hull(*l);
    double half_width = 0;
    for (const Point2& q : *l) half_width = std::max(half_width, std::abs(q.x() - anchor.x()));
    const double clear = 0.4 * half_width;
    const int left = deepest_crease(*l, hull, [&](const Point2& q) { return q.y() < anchor.y() && q.x() > anchor.x() + clear; });
    const int right = deepest_crease(*l, hull, [&](const Point2& q) { return q.y() < anchor.y() && q.x() < anchor.x() - clear; });
    if (left < 0 || right < 0) throw Error(ErrorKind::data, "the back shows no fold on one side");
    Loop one = loop_run(*l, left, right), other = loop_run(*l, right, left);
    auto mean_v = [](const Loop& r) { return centroid(r).y(); };
    const Loop& back = mean_v(one) < mean_v(other) ? one : other;
    Traced t;
    t.value = arc_length(back, true);
    Polyline path;
    for (const Point2& q : tape_path(back)) path.push_back(f.lift(q, at));
    t.paths.push_back(std::move(path));
    return t;
  }

  const Measurer& m_;
  const PointCatalog& catalog_;
  const mesh::Points& p_;
  double floor_ = 0;
  std::map<std::string, Eigen::Vector3d> joints_;
  std::map<std::string, Eigen::Vector3d> points_;
  std::map<std::string, GirthTaken> girths_;
  std::set<std::string> visiting_;
  std::vector<std::unique_ptr<PlaneSlicer>> slicers_;
};

void check_body(const Measurer& m, const mesh::Points& positions) {
  if (positions.rows() != m.vertex_count())
    throw_input("a body of " + std::to_string(positions.rows()) + " vertices: the measurements are defined on the template's topology (" +
                std::to_string(m.vertex_count()) + " vertices)");
}

}  // namespace

Measurer::Measurer(mesh::Triangles triangles, std::vector<body::Landmark> landmarks, const transfer::JointRegressor& joints,
                   std::vector<MeasurementDefinition> definitions)
    : triangles_(std::move(triangles)),
      landmarks_(std::move(landmarks)),
      joints_(joints),
      definitions_(std::move(definitions)),
      points_(definitions_) {
  if (triangles_.size() > 0 && triangles_.maxCoeff() >= joints_.vertex_count)
    throw Error(ErrorKind::data, "the joint regressor is for bodies of " + std::to_string(joints_.vertex_count) +
                                     " vertices; the template's triangles name vertex " + std::to_string(triangles_.maxCoeff()));
}

std::vector<double> Measurer::measure_all(const mesh::Points& positions) const {
  check_body(*this, positions);
  BodyMeasuring b(*this, points_, positions);
  std::vector<double> out;
  out.reserve(definitions_.size());
  for (const auto& d : definitions_) {
    double v = kNaN;
    try {
      v = b.take(d).value;
    } catch (const Error& e) {
      if (e.kind() != ErrorKind::data) throw;  // a body this set cannot measure there: unknown
    }
    out.push_back(v);
  }
  return out;
}

double Measurer::measure(const mesh::Points& positions, std::string_view name) const { return trace(positions, name).value; }

Traced Measurer::trace(const mesh::Points& positions, std::string_view name) const {
  const MeasurementDefinition& d = find_definition(definitions_, name);
  check_body(*this, positions);
  BodyMeasuring b(*this, points_, positions);
  return b.take(d);
}

std::vector<double> Measurer::measure_some(const mesh::Points& positions, const std::vector<std::string>& names) const {
  std::vector<const MeasurementDefinition*> defs;
  defs.reserve(names.size());
  for (const auto& n : names) defs.push_back(&find_definition(definitions_, n));
  check_body(*this, positions);
  BodyMeasuring b(*this, points_, positions);
  std::vector<double> out;
  out.reserve(defs.size());
  for (const auto* d : defs) out.push_back(b.take(*d).value);
  return out;
}

Measurer makehuman_measurer(const mesh::Triangles& triangles, const std::vector<body::Landmark>& landmarks) {
  return Measurer(triangles, landmarks, transfer::default_joint_regressor());
}

}  // namespace bodyspace::anthropometry
