#include "scan/coverage.h"

#include <cmath>

#include "mesh/geometry.h"

namespace bodyspace::scan {

std::vector<bool> observed_vertices(const mesh::Points& body, const spatial::TriangleBvh& scan, double tolerance) {
  std::vector<bool> seen(static_cast<size_t>(body.rows()), false);
  for (Eigen::Index v = 0; v < body.rows(); ++v) {
    const auto cp = scan.closest_point(body.row(v).transpose(), tolerance);
    seen[static_cast<size_t>(v)] = cp.found() && !cp.on_boundary;
  }
  return seen;
}

std::vector<RegionCoverage> region_coverage(const mesh::Points& body, const body::Template& tmpl,
                                            const std::vector<bool>& observed) {
  const mesh::Points n = mesh::vertex_normals(body, tmpl.mesh.triangles);
  const auto box = mesh::bounding_box(body);
  auto landmark = [&](const std::string& name) -> Eigen::Vector3d {
    const int i = tmpl.landmark_index(name);
    return i < 0 ? Eigen::Vector3d::Constant(1e9) : Eigen::Vector3d(body.row(tmpl.landmarks[static_cast<size_t>(i)].vertex).transpose());
  };
  const Eigen::Vector3d crotch = landmark("crotch");
  // The vault of the armpit lies about 3.5 cm below the folds that the axilla
  // landmarks mark: between them and lower, where the arm meets the chest wall.
  const Eigen::Vector3d down(0, -0.035, 0);
  const Eigen::Vector3d armpit_l = 0.5 * (landmark("axilla_front_l") + landmark("axilla_back_l")) + down;
  const Eigen::Vector3d armpit_r = 0.5 * (landmark("axilla_front_r") + landmark("axilla_back_r")) + down;
  std::vector<RegionCoverage> out = {{"soles", 0, 0}, {"top_of_head", 0, 0}, {"armpits", 0, 0}, {"inner_thighs", 0, 0}};
  std::vector<int> missed(out.size(), 0);
  for (Eigen::Index v = 0; v < body.rows(); ++v) {
    const Eigen::Vector3d p = body.row(v).transpose(), nv = n.row(v).transpose();
    bool in[4];
    // Horizontal rays meet surfaces that face straight down or up at more than the
    // grazing limit: those parts of the soles and the crown cannot be seen at all.
    in[0] = p(1) < box.min(1) + 0.02 && nv(1) < -0.98;
    in[1] = p(1) > box.max(1) - 0.04 && nv(1) > 0.96;
    in[2] = ((p - armpit_l).norm() < 0.04 || (p - armpit_r).norm() < 0.04) && nv(1) < -0.3;  // the vault of the armpit faces down
    in[3] = p(1) < crotch(1) && p(1) > crotch(1) - 0.12 && std::abs(p(0)) < 0.12 && nv(0) * p(0) < -0.5 * std::abs(p(0));  // faces the other thigh
    for (size_t r = 0; r < out.size(); ++r)
      if (in[r]) {
        ++out[r].vertices;
        missed[r] += !observed[static_cast<size_t>(v)];
      }
  }
  for (size_t r = 0; r < out.size(); ++r) out[r].unobserved = out[r].vertices ? static_cast<double>(missed[r]) / out[r].vertices : 0.0;
  return out;
}

}  // namespace bodyspace::scan
