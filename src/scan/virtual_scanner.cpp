#include "scan/virtual_scanner.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <queue>

#include "common/errors.h"
#include "mesh/geometry.h"
#include "mesh/smooth_surface.h"
#include "mesh/topology.h"
#include "scan/mesh_cleanup.h"
#include "spatial/triangle_bvh.h"

namespace bodyspace::scan {
namespace {

void check_range(double v, double lo, double hi, const char* name) {
  if (!(v >= lo && v <= hi))
    throw_usage(std::string(name) + " must lie in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + std::to_string(v));
}

// Distance along mesh edges from each vertex to the nearest boundary vertex, up to `cap`.
std::vector<double> distance_to_boundary(const mesh::Mesh& m, double cap) {
  const int n = m.vertex_count();
  std::vector<double> d(static_cast<size_t>(n), cap);
  const auto on = mesh::boundary_vertices(m.triangles, n);
  const mesh::Adjacency adj = mesh::vertex_adjacency(m.triangles, n);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  for (int v = 0; v < n; ++v)
    if (on[static_cast<size_t>(v)]) {
      d[static_cast<size_t>(v)] = 0;
      queue.push({0.0, v});
    }
  while (!queue.empty()) {
    const auto [dv, v] = queue.top();
    queue.pop();
    if (dv > d[static_cast<size_t>(v)]) continue;
    for (int k = adj.offsets[static_cast<size_t>(v)]; k < adj.offsets[static_cast<size_t>(v) + 1]; ++k) {
      const int w = adj.neighbors[static_cast<size_t>(k)];
      const double nd = dv + (m.positions.row(v) - m.positions.row(w)).norm();
      if (nd < d[static_cast<size_t>(w)]) {
        d[static_cast<size_t>(w)] = nd;
        queue.push({nd, w});
      }
    }
  }
  return d;
}

// A strip of triangles across the gap between the thighs, just below the crotch, joining
// scan vertices on the two inner thighs (what stitching software sometimes leaves).
int add_thigh_bridge(mesh::Mesh& scan, const mesh::Points& body, const body::Template& tmpl, const spatial::TriangleBvh& body_bvh) {
  const int c = tmpl.landmark_index("crotch");
  if (c < 0) return 0;
  const Eigen::Vector3d crotch = body.row(tmpl.landmarks[static_cast<size_t>(c)].vertex).transpose();
  const spatial::TriangleBvh scan_bvh(scan.positions, scan.triangles);
  auto nearest_scan_vertex = [&](const Eigen::Vector3d& p) {
    const auto cp = scan_bvh.closest_point(p, 0.03);
    if (!cp.found()) return -1;
    int best = scan.triangles(cp.triangle, 0);
    for (int k = 1; k < 3; ++k)
      if ((scan.positions.row(scan.triangles(cp.triangle, k)).transpose() - p).norm() <
          (scan.positions.row(best).transpose() - p).norm())
        best = scan.triangles(cp.triangle, k);
    return best;
  };
  std::vector<int> left, right;
  for (int i = 0; i < 5; ++i) {
    const Eigen::Vector3d o(crotch(0), crotch(1) - 0.05 - 0.012 * i, crotch(2));
    const auto l = body_bvh.intersect(o, Eigen::Vector3d::UnitX(), 0, 0.3);
    const auto r = body_bvh.intersect(o, -Eigen::Vector3d::UnitX(), 0, 0.3);
    if (!l.hit || !r.hit) continue;
    const int a = nearest_scan_vertex(l.point), b = nearest_scan_vertex(r.point);
    if (a < 0 || b < 0) continue;
    left.push_back(a);
    right.push_back(b);
  }
  if (left.size() < 2) return 0;
  std::vector<Eigen::RowVector3i> extra;
  for (size_t i = 0; i + 1 < left.size(); ++i) {
    extra.emplace_back(left[i], left[i + 1], right[i + 1]);
    extra.emplace_back(left[i], right[i + 1], right[i]);
  }
  const Eigen::Index f0 = scan.triangles.rows();
  scan.triangles.conservativeResize(f0 + static_cast<Eigen::Index>(extra.size()), 3);
  for (size_t i = 0; i < extra.size(); ++i) scan.triangles.row(f0 + static_cast<Eigen::Index>(i)) = extra[i];
  return static_cast<int>(extra.size());
}

}  // namespace

void ScanOptions::set_seed(std::uint64_t seed) {
  heads.seed = seed;
  markers.seed = seed;
}

void ScanOptions::validate() const {
  check_range(heads.noise_m * 1000, 0, 10, "--noise-mm");
  check_range(markers.placement_noise_m * 1000, 0, 50, "--marker-noise-mm");
  check_range(heads.distance_m, 0.8, 3.0, "head distance (m)");
  check_range(heads.spacing_m * 1000, 0.5, 10, "ray spacing (mm)");
  check_range(heads.grazing_limit_deg, 30, 89, "grazing limit (deg)");
  check_range(fusion.voxel_m * 1000, 1, 20, "--voxel-mm");
  if (heads.angles_deg.empty()) throw_usage("the scanner needs at least one head");
  if (markers.drop < 0) throw_usage("--drop-markers must not be negative");
  if (skin_segments < 1 || skin_segments > 8) throw_usage("skin segments must be between 1 and 8, not " + std::to_string(skin_segments));
}

mesh::Points place_body(const mesh::Points& body, double turn_deg, double x, double z) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(turn_deg * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
  return (body * R.transpose()).rowwise() + Eigen::RowVector3d(x, 0, z);
}

namespace {

// 1. What each head sees: the skin, not its facets. The rest keeps to the facets, whose
//    triangles carry the texture and the landmarks: 80 % of the skin lies within 0.4 mm of
//    them and 98 % within 1 mm (up to 2 mm at the fingers), inside the visibility tolerance
//    of the confidence pass.
std::vector<RangeImage> range_images(const mesh::Points& body, const mesh::Triangles& tris, const spatial::TriangleBvh& body_bvh,
                                     const mesh::Points& face_n, const ScanOptions& o) {
  if (o.skin_segments > 1) {
    const mesh::SmoothTessellation skin = mesh::smooth_tessellation(body, tris, o.skin_segments);
    const spatial::TriangleBvh skin_bvh(skin.positions, skin.triangles);
    return scan_heads(skin_bvh, mesh::face_normals(skin.positions, skin.triangles), o.heads, o.threads);
  }
  return scan_heads(body_bvh, face_n, o.heads, o.threads);
}

// 2. One surface from all of them: fused in a TSDF volume over the body's box, then cleaned
//    (small components, pinholes, non-manifold triangles), with vertex normals.
void fuse_heads(const mesh::Points& body, const std::vector<RangeImage>& heads, const ScanOptions& o, Scan& scan) {
  const auto box = mesh::bounding_box(body);
  FusionOptions fusion = o.fusion;
  fusion.threads = o.threads;
  TsdfVolume volume(box.min, box.max, fusion);
  volume.integrate(heads);
  scan.mesh = volume.extract();
  CleanupOptions cleanup;
  cleanup.min_component_triangles = o.min_component_triangles;
  cleanup.max_filled_perimeter_m = 8 * o.fusion.voxel_m;
  const CleanupStats cleaned = clean_scan_mesh(scan.mesh, cleanup);
  scan.stats.removed_components = cleaned.removed_components;
  scan.stats.filled_pinholes = cleaned.filled_holes;
  scan.stats.non_manifold_removed = cleaned.non_manifold_triangles;
  scan.mesh.normals = mesh::vertex_normals(scan.mesh.positions, scan.mesh.triangles);
}

// What confidence and colour are read from: the real body (its BVH and facet normals), and
// the heads' geometry.
struct ScanLookup {
  const spatial::TriangleBvh& body_bvh;
  const mesh::Points& face_n;
  const std::vector<RangeImage>& heads;
  double cos_limit;    // the grazing limit's cosine
  double visible_tol;  // how far the real surface may lie from a scan point that sees it
};

// The best cosine of incidence over the heads that see scan point p on the real surface
// (0 when none does within the grazing limit).
double best_incidence(const Eigen::Vector3d& p, const ScanLookup& look) {
  double best = 0;
  for (const RangeImage& h : look.heads) {
    const Eigen::Vector3d o_h(h.axis_point(0), p(1), h.axis_point(2));
    Eigen::Vector3d dir = p - o_h;
    const double dist = dir.norm();
    if (dist < 1e-9) continue;
    dir /= dist;
    const auto hit = look.body_bvh.intersect(o_h, dir, 0, dist + 0.05);
    if (!hit.hit || std::abs(hit.t - dist) > look.visible_tol) continue;
    const double c = -dir.dot(look.face_n.row(hit.triangle).transpose());
    if (c >= look.cos_limit) best = std::max(best, c);
  }
  return best;
}

// 4. Colour: the texture at the template UV of the nearest point of the real body.
Rgb body_colour(const Eigen::Vector3d& p, const spatial::TriangleBvh& body_bvh, const body::Template& tmpl,
                const ScanTexture& texture) {
  const auto cp = body_bvh.closest_point(p);
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();
  for (int k = 0; k < 3; ++k) uv += cp.barycentric(k) * tmpl.texcoords.row(tmpl.corner_texcoords(cp.triangle, k)).transpose();
  return texture.sample(uv(0), uv(1));
}

// 3. Confidence: the best cosine of incidence, tapered to zero over the last 15 mm before a
//    hole's rim; and 4. colour, per scan vertex.
void add_confidence_and_colour(mesh::Mesh& m, const ScanLookup& look, const body::Template& tmpl, const ScanTexture& texture) {
  constexpr double kRimTaper = 0.015;
  const int n = m.vertex_count();
  const std::vector<double> rim = distance_to_boundary(m, kRimTaper);
  m.confidence.setZero(n);
  m.colors.resize(n, 3);
  for (int v = 0; v < n; ++v) {
    const Eigen::Vector3d p = m.positions.row(v).transpose();
    const double best = best_incidence(p, look);
    m.confidence(v) = static_cast<float>(best * std::min(1.0, rim[static_cast<size_t>(v)] / kRimTaper));
    const Rgb c = body_colour(p, look.body_bvh, tmpl, texture);
    m.colors.row(v) << c.r, c.g, c.b;
  }
}

// 5. The holes' count and total rim length (before any bridge is added).
void add_hole_statistics(const mesh::Mesh& m, ScanStats& stats) {
  const auto loops = mesh::boundary_loops(m.triangles, m.vertex_count());
  stats.boundary_loops = static_cast<int>(loops.size());
  for (const auto& loop : loops)
    for (size_t k = 0; k < loop.size(); ++k)
      stats.boundary_length_m += (m.positions.row(loop[k]) - m.positions.row(loop[(k + 1) % loop.size()])).norm();
}

}  // namespace

Scan scan_body(const mesh::Points& body, const body::Template& tmpl, const ScanTexture& texture, const ScanOptions& o) {
  o.validate();
  const auto t0 = std::chrono::steady_clock::now();
  if (body.rows() != tmpl.vertex_count())
    throw_input("the body has " + std::to_string(body.rows()) + " vertices, but a body in template topology has " +
                std::to_string(tmpl.vertex_count()));
  const mesh::Triangles& tris = tmpl.mesh.triangles;
  const spatial::TriangleBvh body_bvh(body, tris);
  const mesh::Points face_n = mesh::face_normals(body, tris);

  const std::vector<RangeImage> heads = range_images(body, tris, body_bvh, face_n, o);
  Scan scan;
  for (size_t k = 0; k < heads.size(); ++k)
    scan.stats.heads.push_back({o.heads.angles_deg[k], heads[k].rows * heads[k].cols, heads[k].measured_count(), heads[k].grazing_dropped});
  fuse_heads(body, heads, o, scan);
  mesh::Mesh& m = scan.mesh;

  const double cos_limit = std::cos(o.heads.grazing_limit_deg * M_PI / 180.0);
  const double visible_tol = 4 * o.heads.noise_m + o.fusion.voxel_m;
  add_confidence_and_colour(m, ScanLookup{body_bvh, face_n, heads, cos_limit, visible_tol}, tmpl, texture);

  // 5. Optional stitching artefact, then statistics of the holes.
  add_hole_statistics(m, scan.stats);
  if (o.bridge) scan.stats.bridge_triangles = add_thigh_bridge(m, body, tmpl, body_bvh);
  scan.stats.vertices = m.vertex_count();
  scan.stats.triangles = m.triangle_count();

  // 6. Markers on the scan, and what of the body the scan saw.
  const spatial::TriangleBvh scan_bvh(m.positions, m.triangles);
  scan.markers = place_markers(body, mesh::vertex_normals(body, tris), tmpl.landmarks, scan_bvh, o.markers);
  scan.observed = observed_vertices(body, scan_bvh, visible_tol);
  scan.stats.observed_fraction =
      static_cast<double>(std::count(scan.observed.begin(), scan.observed.end(), true)) / static_cast<double>(body.rows());
  scan.stats.regions = region_coverage(body, tmpl, scan.observed);
  scan.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return scan;
}

}  // namespace bodyspace::scan
