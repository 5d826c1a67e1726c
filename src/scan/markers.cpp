#include "scan/markers.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <set>
#include <unordered_map>

#include "common/errors.h"
#include "common/random.h"
#include "common/text.h"

namespace bodyspace::scan {

std::vector<Marker> place_markers(const mesh::Points& body, const mesh::Points& normals,
                                  const std::vector<body::Landmark>& landmarks, const spatial::TriangleBvh& scan,
                                  const MarkerOptions& o) {
  if (o.drop < 0 || o.drop > static_cast<int>(landmarks.size()))
    throw_usage("--drop-markers must lie in [0, " + std::to_string(landmarks.size()) + "], got " + std::to_string(o.drop));
  Random rng(o.seed ^ 0x6d61726b657273ull);  // "markers": its own stream, apart from the scan's noise
  // Which to drop: the first `drop` of a seeded shuffle.
  std::vector<int> order(landmarks.size());
  std::iota(order.begin(), order.end(), 0);
  for (size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[static_cast<size_t>(rng.next() % i)]);
  const std::set<int> dropped(order.begin(), order.begin() + o.drop);
  std::vector<Marker> out;
  for (size_t i = 0; i < landmarks.size(); ++i) {
    const Eigen::Vector3d v = body.row(landmarks[i].vertex).transpose();
    Eigen::Vector3d n = normals.row(landmarks[i].vertex).transpose();
    if (n.norm() < 1e-9) n = Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d t1 = n.unitOrthogonal(), t2 = n.cross(t1);
    const double a = rng.normal(0, o.placement_noise_m), b = rng.normal(0, o.placement_noise_m);
    if (dropped.count(static_cast<int>(i))) continue;
    const auto cp = scan.closest_point(v + a * t1 + b * t2);
    out.push_back({landmarks[i].name, cp.found() ? cp.point : v});
  }
  return out;
}

std::string markers_to_csv(const std::vector<Marker>& markers) {
  std::string out = "name,x,y,z\n";
  char buf[128];
  for (const Marker& m : markers) {
    std::snprintf(buf, sizeof(buf), ",%.6f,%.6f,%.6f\n", m.position(0), m.position(1), m.position(2));
    out += m.name + buf;
  }
  return out;
}

std::vector<Marker> parse_markers(std::string_view csv, std::string_view source) {
  const std::string src(source);
  std::vector<Marker> out;
  std::set<std::string> names;
  bool header = true;
  for_each_line(csv, [&](std::string_view line, int line_no) {
    if (line.empty() || line[0] == '#') return;
    const std::string at = src + ":" + std::to_string(line_no) + ": ";
    if (header) {
      header = false;
      if (line.rfind("name,x,y,z", 0) == 0) return;
    }
    const std::vector<std::string_view> f = split(line, ',');
    if (f.size() != 4) throw_input(at + "expected 4 fields (name,x,y,z), found " + std::to_string(f.size()));
    Marker m{std::string(f[0]), {}};
    for (int k = 0; k < 3; ++k) {
      std::string_view t = f[static_cast<size_t>(k) + 1];
      while (!t.empty() && t.front() == ' ') t.remove_prefix(1);
      const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), m.position(k));
      if (ec != std::errc() || p != t.data() + t.size() || !std::isfinite(m.position(k)))
        throw_input(at + "coordinate '" + std::string(t) + "' of marker '" + m.name + "' is not a finite number");
    }
    if (!names.insert(m.name).second) throw_input(at + "duplicate marker '" + m.name + "'");
    out.push_back(std::move(m));
  });
  // Every caller was given the file to fit with markers: an empty one is a mistake, not a
  // markerless fit in disguise.
  if (out.empty()) throw_input(std::string(source) + ": no markers (a markers file has a name,x,y,z row for each)");
  return out;
}

std::vector<ResolvedMarker> resolve_markers(const std::vector<body::Landmark>& landmarks, const std::vector<Marker>& markers,
                                            const std::string& whose) {
  std::unordered_map<std::string_view, int> vertex;
  vertex.reserve(landmarks.size());
  for (const body::Landmark& l : landmarks) vertex.emplace(l.name, l.vertex);
  std::vector<ResolvedMarker> out;
  out.reserve(markers.size());
  std::string unknown;
  for (const Marker& m : markers) {
    const auto it = vertex.find(m.name);
    if (it == vertex.end())
      unknown += (unknown.empty() ? "" : ", ") + m.name;
    else
      out.push_back({it->second, m.position});
  }
  if (!unknown.empty()) throw_input("markers " + whose + " does not know: " + unknown);
  return out;
}

void require_markers_on_scan(const mesh::Points& scan_positions, const std::vector<Marker>& markers) {
  if (markers.empty() || scan_positions.rows() == 0) return;
  const Eigen::RowVector3d lo = scan_positions.colwise().minCoeff(), hi = scan_positions.colwise().maxCoeff();
  const double reach = 0.5 * (hi - lo).norm();
  const Eigen::RowVector3d centre = 0.5 * (lo + hi);
  int far = 0;
  for (const Marker& m : markers) {
    if (!m.position.allFinite()) throw_input("marker '" + m.name + "' has a coordinate that is not a finite number");
    far += (m.position.transpose() - centre).norm() > 1.5 * reach;
  }
  if (far > 0) {
    char reach_text[32];
    std::snprintf(reach_text, sizeof reach_text, "%.2f", reach);
    throw_input(std::to_string(far) + " of the " + std::to_string(markers.size()) +
                " markers lie far outside the scan (beyond 1.5 times its half-diagonal of " + reach_text +
                " m from its centre): are they in other units than the scan, or of another scan?");
  }
}

}  // namespace bodyspace::scan
