#include "scan/scan_files.h"

#include <nlohmann/json.hpp>

#include "common/errors.h"
#include "common/file_util.h"
#include "mesh/ply_io.h"

namespace bodyspace::scan {

std::string scan_meta_json(const Scan& scan, const ScanOptions& o, const std::string& body_source,
                           const std::string& texture_source) {
  nlohmann::ordered_json j;
  j["generator"] = "bodyspace scan-sim";
  j["body"] = body_source;
  j["texture"] = texture_source;
  auto& p = j["parameters"];
  p["seed"] = o.heads.seed;
  p["head_angles_deg"] = o.heads.angles_deg;
  p["head_distance_m"] = o.heads.distance_m;
  p["ray_spacing_m"] = o.heads.spacing_m;
  p["grazing_limit_deg"] = o.heads.grazing_limit_deg;
  p["noise_m"] = o.heads.noise_m;
  p["voxel_m"] = o.fusion.voxel_m;
  p["truncation_m"] = o.fusion.truncation_m;
  p["behind_m"] = o.fusion.behind_m;
  p["marker_noise_m"] = o.markers.placement_noise_m;
  p["drop_markers"] = o.markers.drop;
  p["bridge"] = o.bridge;
  p["skin_segments"] = o.skin_segments;  // 1: the flat facets were scanned
  p["min_component_triangles"] = o.min_component_triangles;
  for (const HeadStats& h : scan.stats.heads)
    j["heads"].push_back({{"angle_deg", h.angle_deg}, {"rays", h.rays}, {"measured", h.measured}, {"grazing_dropped", h.grazing_dropped}});
  j["vertices"] = scan.stats.vertices;
  j["triangles"] = scan.stats.triangles;
  j["markers"] = scan.markers.size();
  j["removed_components"] = scan.stats.removed_components;
  j["filled_pinholes"] = scan.stats.filled_pinholes;
  j["non_manifold_triangles_removed"] = scan.stats.non_manifold_removed;
  j["bridge_triangles"] = scan.stats.bridge_triangles;
  auto& holes = j["holes"];
  holes["boundary_loops"] = scan.stats.boundary_loops;
  holes["boundary_length_m"] = scan.stats.boundary_length_m;
  holes["observed_body_fraction"] = scan.stats.observed_fraction;
  for (const RegionCoverage& r : scan.stats.regions)
    holes["regions"][r.region] = {{"vertices", r.vertices}, {"unobserved_fraction", r.unobserved}};
  j["seconds"] = scan.stats.seconds;
  return j.dump(2) + "\n";
}

void write_scan(const Scan& scan, const ScanOptions& options, const std::filesystem::path& dir, const std::string& body_source,
                const std::string& texture_source) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw_input(dir.string() + ": cannot create: " + ec.message());
  mesh::write_ply(scan.mesh, dir / "scan.ply", {mesh::PlyFormat::binary_little_endian, false, "bodyspace scan-sim"});
  write_file_atomic(dir / "markers.csv", markers_to_csv(scan.markers));
  write_file_atomic(dir / "meta.json", scan_meta_json(scan, options, body_source, texture_source));
}

}  // namespace bodyspace::scan
