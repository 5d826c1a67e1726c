#include "fit/poor_regions.h"

#include <charconv>
#include <queue>

#include "common/errors.h"
#include "common/file_util.h"
#include "common/text.h"
#include "mesh/geometry.h"
#include "mesh/topology.h"
#include "spatial/triangle_bvh.h"

namespace bodyspace::fit {

std::vector<int> default_poor_regions(body::MakeHuman& model) {
  const body::Template& t = model.body_template();
  const auto& sk = model.skeleton();
  const auto& w = model.skin_weights();
  std::vector<char> in(static_cast<size_t>(t.vertex_count()), 0);
  for (int v = 0; v < t.vertex_count(); ++v) {
    double finger = 0;
    for (int k = w.offsets[static_cast<size_t>(v)]; k < w.offsets[static_cast<size_t>(v) + 1]; ++k)
      // Fingers and toes: thin, close together, scanned ragged or fused (toes in the poor
      // region took a fit's flipped triangles on the feet from ~80 to ~20; MakeHuman's toes
      // hold some 2400 vertices, most of the feet's).
      if (const std::string& bone = sk.bones[static_cast<size_t>(w.bone[static_cast<size_t>(k)])].name;
          bone.rfind("finger", 0) == 0 || bone.rfind("toe", 0) == 0)
        finger += w.weight[static_cast<size_t>(k)];
    if (finger > 0.5) in[static_cast<size_t>(v)] = 1;
  }
  for (const char* ear : {"tragion_l", "tragion_r"}) {
    const int li = t.landmark_index(ear);
    if (li < 0) continue;
    const Eigen::Vector3d c = t.mesh.positions.row(t.landmarks[static_cast<size_t>(li)].vertex).transpose();
    for (int v = 0; v < t.vertex_count(); ++v) {
      const Eigen::Vector3d p = t.mesh.positions.row(v).transpose();
      if ((p - c).norm() < 0.035 && std::abs(p(0)) > std::abs(c(0)) - 0.012) in[static_cast<size_t>(v)] = 1;
    }
  }
  // The eyes and the lips: folds finer than a scanner resolves (eyelids over the eyeball,
  // the mouth's corners); fitted to a smooth scan they crumple, so they come from the template.
  std::vector<std::pair<Eigen::Vector3d, double>> balls;
  for (const char* eye : {"eye.L", "eye.R"})
    if (t.rest_bone_heads.count(eye)) balls.emplace_back(t.rest_bone_heads.at(eye), 0.022);
  const int up = t.landmark_index("labrale_superius"), lo = t.landmark_index("labrale_inferius");
  if (up >= 0 && lo >= 0)
    balls.emplace_back(0.5 * (t.mesh.positions.row(t.landmarks[static_cast<size_t>(up)].vertex) +
                              t.mesh.positions.row(t.landmarks[static_cast<size_t>(lo)].vertex)).transpose(),
                       0.028);
  for (int v = 0; v < t.vertex_count(); ++v)
    for (const auto& [c, r] : balls)
      if ((t.mesh.positions.row(v).transpose() - c).norm() < r) in[static_cast<size_t>(v)] = 1;
  // The insides of the mouth, nostrils and eyelids: head vertices whose outward normal runs
  // back into the head. A scanner never sees them, and their closest scan points would be
  // on the outer face.
  const int chin = t.landmark_index("menton");
  if (chin >= 0) {
    const double neck_y = t.mesh.positions(t.landmarks[static_cast<size_t>(chin)].vertex, 1) - 0.01;
    const mesh::Points normals = mesh::vertex_normals(t.mesh.positions, t.mesh.triangles);
    const spatial::TriangleBvh bvh(t.mesh.positions, t.mesh.triangles);
    for (int v = 0; v < t.vertex_count(); ++v) {
      if (t.mesh.positions(v, 1) < neck_y) continue;
      const Eigen::Vector3d nv = normals.row(v).transpose(), p = t.mesh.positions.row(v).transpose();
      if (bvh.occluded(p + 0.001 * nv, nv, 0.0, 0.08)) in[static_cast<size_t>(v)] = 1;
    }
  }
  std::vector<int> out;
  for (int v = 0; v < t.vertex_count(); ++v)
    if (in[static_cast<size_t>(v)]) out.push_back(v);
  return out;
}

std::vector<int> read_region_file(const std::filesystem::path& path, int vertex_count) {
  const std::string src = path.string();
  std::vector<int> out;
  for_each_line(read_file(path), [&](std::string_view line, int line_no) {
    const size_t hash = line.find('#');
    if (hash != std::string_view::npos) line = line.substr(0, hash);
    size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && (line[i] == ' ' || line[i] == ',' || line[i] == '\t')) ++i;
      size_t j = i;
      while (j < line.size() && line[j] != ' ' && line[j] != ',' && line[j] != '\t') ++j;
      if (j > i) {
        int v = -1;
        const auto [p, ec] = std::from_chars(line.data() + i, line.data() + j, v);
        if (ec != std::errc() || p != line.data() + j || v < 0 || v >= vertex_count)
          throw_input(src + ":" + std::to_string(line_no) + ": '" + std::string(line.substr(i, j - i)) +
                      "' is no template vertex id (0.." + std::to_string(vertex_count - 1) + ")");
        out.push_back(v);
      }
      i = j;
    }
  });
  return out;
}

Eigen::VectorXd region_factors(const mesh::Points& positions, const mesh::Triangles& triangles, const std::vector<int>& region,
                               double taper) {
  const auto n = static_cast<int>(positions.rows());
  Eigen::VectorXd f = Eigen::VectorXd::Ones(n);
  if (region.empty()) return f;
  std::vector<char> in(static_cast<size_t>(n), 0);
  for (int v : region) in[static_cast<size_t>(v)] = 1;
  const mesh::Adjacency adj = mesh::vertex_adjacency(triangles, n);
  // Dijkstra from the border (region vertices with a neighbour outside), inside the region.
  std::vector<double> d(static_cast<size_t>(n), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
  for (int v : region)
    for (int k = adj.offsets[static_cast<size_t>(v)]; k < adj.offsets[static_cast<size_t>(v) + 1]; ++k)
      if (!in[static_cast<size_t>(adj.neighbors[static_cast<size_t>(k)])]) {
        d[static_cast<size_t>(v)] = 0;
        q.push({0.0, v});
        break;
      }
  while (!q.empty()) {
    const auto [dv, v] = q.top();
    q.pop();
    if (dv > d[static_cast<size_t>(v)]) continue;
    for (int k = adj.offsets[static_cast<size_t>(v)]; k < adj.offsets[static_cast<size_t>(v) + 1]; ++k) {
      const int w = adj.neighbors[static_cast<size_t>(k)];
      if (!in[static_cast<size_t>(w)]) continue;
      const double nd = dv + (positions.row(v) - positions.row(w)).norm();
      if (nd < d[static_cast<size_t>(w)]) {
        d[static_cast<size_t>(w)] = nd;
        q.push({nd, w});
      }
    }
  }
  for (int v : region) f(v) = std::clamp(1.0 - d[static_cast<size_t>(v)] / taper, 0.0, 1.0);
  return f;
}

Eigen::VectorXd poor_region_weights(const Eigen::VectorXd& factors, double floor) {
  return (floor + (1 - floor) * factors.array()).matrix();
}

}  // namespace bodyspace::fit
