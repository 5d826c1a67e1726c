#include "body/landmarks.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>

#include "common/embedded.h"
#include "common/errors.h"
#include "common/text.h"

namespace bodyspace::body {
namespace {

// Splits one CSV line on commas; the last field may contain commas (descriptions).
std::vector<std::string> split_fields(std::string_view line, size_t fields) {
  std::vector<std::string> out;
  size_t start = 0;
  while (out.size() + 1 < fields) {
    const size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) break;
    out.emplace_back(line.substr(start, comma - start));
    start = comma + 1;
  }
  out.emplace_back(line.substr(start));
  return out;
}

// Data lines only: blank lines and '#' comments are skipped.
template <typename F>
void for_each_data_line(std::string_view text, F&& f) {
  for_each_line(text, [&](std::string_view line, int line_no) {
    if (!line.empty() && line[0] != '#') f(line, line_no);
  });
}

std::string mirror_bone(std::string s) {
  // Mirror every ".L" bone suffix (and, for safety, ".R") in a rule expression.
  std::string out;
  for (size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '.' && i + 1 < s.size() && (s[i + 1] == 'L' || s[i + 1] == 'R') &&
        (i + 2 == s.size() || s[i + 2] == ':' || s[i + 2] == '+' || s[i + 2] == ' ')) {
      out += '.';
      out += s[i + 1] == 'L' ? 'R' : 'L';
      ++i;
    } else {
      out += s[i];
    }
  }
  return out;
}

}  // namespace

std::vector<Landmark> parse_landmarks(std::string_view csv, std::string_view source, int vertex_count) {
  const std::string src(source);
  std::vector<Landmark> out;
  std::set<std::string> names;
  bool header = true;
  for_each_data_line(csv, [&](std::string_view line, int line_no) {
    if (header) {
      header = false;
      if (line.rfind("name,vertex", 0) != 0) throw_input(src + ":" + std::to_string(line_no) + ": expected the header 'name,vertex,description'");
      return;
    }
    auto f = split_fields(line, 3);
    if (f.size() == 2) f.emplace_back();  // the description is optional
    if (f.size() != 3) throw_input(src + ":" + std::to_string(line_no) + ": expected name,vertex[,description]");
    int v = -1;
    const auto [p, ec] = std::from_chars(f[1].data(), f[1].data() + f[1].size(), v);
    if (ec != std::errc() || p != f[1].data() + f[1].size())
      throw_input(src + ":" + std::to_string(line_no) + ": vertex '" + f[1] + "' is not an integer");
    if (v < 0 || v >= vertex_count)
      throw_input(src + ":" + std::to_string(line_no) + ": landmark '" + f[0] + "' names vertex " + std::to_string(v) +
                  ", but the template has " + std::to_string(vertex_count) + " vertices");
    if (!names.insert(f[0]).second) throw_input(src + ":" + std::to_string(line_no) + ": duplicate landmark '" + f[0] + "'");
    out.push_back({f[0], v, f[2]});
  });
  return out;
}

std::vector<Landmark> default_landmarks(int vertex_count) {
  return parse_landmarks(embedded::landmarks_csv(), "data/landmarks.csv", vertex_count);
}

std::vector<LandmarkRule> parse_landmark_rules(std::string_view csv, std::string_view source) {
  const std::string src(source);
  std::vector<LandmarkRule> rules;
  bool header = true;
  for_each_data_line(csv, [&](std::string_view line, int line_no) {
    if (header) {
      header = false;
      return;
    }
    const auto f = split_fields(line, 6);
    const std::string at = src + ":" + std::to_string(line_no) + ": ";
    if (f.size() != 6) throw_input(at + "expected 6 fields (name,side,anchor,direction,radius_m,description)");
    LandmarkRule r{f[0], f[1], f[2], f[3], 0.0, f[5]};
    if (r.side != "M" && r.side != "LR") throw_input(at + "side must be M or LR, got '" + r.side + "'");
    const auto [p, ec] = std::from_chars(f[4].data(), f[4].data() + f[4].size(), r.radius);
    if (ec != std::errc() || !(r.radius > 0)) throw_input(at + "radius_m must be a positive number, got '" + f[4] + "'");
    rules.push_back(std::move(r));
  });
  return rules;
}

std::vector<Landmark> derive_landmarks(const std::vector<LandmarkRule>& rules, const mesh::Points& positions,
                                       const std::map<std::string, Eigen::Vector3d>& bone_heads,
                                       const std::map<std::string, Eigen::Vector3d>& bone_tails) {
  auto bone_point = [&](const std::string& rule, const std::string& term) -> Eigen::Vector3d {
    const size_t colon = term.find(':');
    const std::string bone = term.substr(0, colon), where = colon == std::string::npos ? "head" : term.substr(colon + 1);
    const auto h = bone_heads.find(bone), t = bone_tails.find(bone);
    if (h == bone_heads.end() || t == bone_tails.end()) throw_data("landmark rule '" + rule + "': unknown bone '" + bone + "'");
    if (where == "head") return h->second;
    if (where == "tail") return t->second;
    if (where == "mid") return 0.5 * (h->second + t->second);
    throw_data("landmark rule '" + rule + "': '" + where + "' is not head, tail or mid");
  };
  auto solve = [&](const std::string& name, const std::string& side, const std::string& anchor_expr,
                   const std::string& dir_expr, double radius, const std::string& description) {
    Eigen::Vector3d anchor = Eigen::Vector3d::Zero();
    int terms = 0;
    std::stringstream ss(anchor_expr);
    for (std::string term; std::getline(ss, term, '+');) {
      anchor += bone_point(name, term);
      ++terms;
    }
    anchor /= std::max(terms, 1);
    Eigen::Vector3d dir;
    if (dir_expr.rfind("bone:", 0) == 0) {
      const std::string bone = dir_expr.substr(5);
      dir = bone_point(name, bone + ":tail") - bone_point(name, bone + ":head");
    } else {
      std::stringstream ds(dir_expr);
      if (!(ds >> dir(0) >> dir(1) >> dir(2))) throw_data("landmark rule '" + name + "': bad direction '" + dir_expr + "'");
    }
    if (dir.norm() == 0) throw_data("landmark rule '" + name + "': zero direction");
    dir.normalize();
    int best = -1;
    double best_score = -std::numeric_limits<double>::infinity();
    for (Eigen::Index v = 0; v < positions.rows(); ++v) {
      const Eigen::Vector3d p = positions.row(v).transpose();
      const double x = p(0);
      if (side == "M" && std::abs(x) >= 1e-3) continue;
      if (side == "L" && x <= 0) continue;
      if (side == "R" && x >= 0) continue;
      if ((p - anchor).norm() > radius) continue;
      const double score = (p - anchor).dot(dir);
      if (score > best_score + 1e-12) {
        best_score = score;
        best = static_cast<int>(v);
      }
    }
    if (best < 0) throw_data("landmark rule '" + name + "': no template vertex qualifies");
    return Landmark{name, best, description};
  };
  std::vector<Landmark> out;
  for (const LandmarkRule& r : rules) {
    if (r.side == "M") {
      out.push_back(solve(r.name, "M", r.anchor, r.direction, r.radius, r.description));
    } else {
      out.push_back(solve(r.name + "_l", "L", r.anchor, r.direction, r.radius, "left " + r.description));
      std::string mirrored_dir = mirror_bone(r.direction);
      if (mirrored_dir.rfind("bone:", 0) != 0) {
        std::stringstream ds(mirrored_dir);
        double x = 0, y = 0, z = 0;
        ds >> x >> y >> z;
        std::ostringstream os;
        os << -x << ' ' << y << ' ' << z;
        mirrored_dir = os.str();
      }
      out.push_back(solve(r.name + "_r", "R", mirror_bone(r.anchor), mirrored_dir, r.radius, "right " + r.description));
    }
  }
  return out;
}

std::string landmarks_to_csv(const std::vector<Landmark>& landmarks) {
  std::string out = "name,vertex,description\n";
  for (const Landmark& l : landmarks) out += l.name + "," + std::to_string(l.vertex) + "," + l.description + "\n";
  return out;
}

}  // namespace bodyspace::body
