// bodyspace scan-sim BODY.ply|POPULATION_DIR --out DIR [--seed S] [--noise-mm] [--marker-noise-mm]
//                  [--drop-markers K] [--bridge] [--faceted] [--texture PNG] [--voxel-mm] [--turn-deg D] [--shift X,Z]
#include <filesystem>
#include <iostream>

#include "common/errors.h"
#include "common/progress.h"
#include "common/table.h"
#include "context.h"
#include "mesh/mesh_file.h"
#include "scan/scan_files.h"

namespace bodyspace::cli {

void attach_scan_sim(CLI::App& sub, Context& ctx) {
  static std::string input, out, texture_path;
  static std::uint64_t seed = 1;
  static double noise_mm = 1.0, marker_noise_mm = 5.0, voxel_mm = 4.0, turn_deg = 0;
  static std::vector<double> shift;
  static int drop = 0;
  static bool bridge = false, faceted = false;
  sub.add_option("BODY", input, "A body in template topology (.ply/.obj), or a population folder (with bodies/*.ply)")->required();
  sub.add_option("--out,-o", out, "Output folder (one sub-folder per body for a population)")->required();
  sub.add_option("--seed", seed, "Random seed (range noise, marker placement, dropped markers)")->capture_default_str();
  sub.add_option("--noise-mm", noise_mm, "Range noise sigma along each ray, mm")->capture_default_str();
  sub.add_option("--marker-noise-mm", marker_noise_mm, "Marker placement noise sigma along the skin, mm")->capture_default_str();
  sub.add_option("--drop-markers", drop, "Leave out this many markers, chosen at random")->capture_default_str();
  sub.add_flag("--bridge", bridge, "Add a spurious bridge of triangles between the inner thighs");
  sub.add_flag("--faceted", faceted, "Scan the body's flat facets, not the smooth skin they stand for (curved PN triangles)");
  sub.add_option("--texture", texture_path, "PNG texture in the template's UV space (default: 8x8 checkerboard)");
  sub.add_option("--voxel-mm", voxel_mm, "Fusion voxel size, mm")->capture_default_str();
  sub.add_option("--turn-deg", turn_deg, "The person stands turned by this many degrees about the vertical (the scan and its markers "
                                         "follow; the placed body is written as placed_body.ply)")
      ->check(CLI::Range(-360.0, 360.0));
  sub.add_option("--shift", shift, "... and stands shifted by X,Z metres on the floor")->expected(2)->delimiter(',');
  sub.callback([&ctx] {
    scan::ScanOptions o;
    o.set_seed(seed);
    o.heads.noise_m = noise_mm / 1000.0;
    o.markers.placement_noise_m = marker_noise_mm / 1000.0;
    o.markers.drop = drop;
    o.bridge = bridge;
    o.skin_segments = faceted ? 1 : o.skin_segments;
    o.fusion.voxel_m = voxel_mm / 1000.0;
    o.fusion.truncation_m = 3 * o.fusion.voxel_m;
    o.fusion.behind_m = 2 * o.fusion.voxel_m;
    o.validate();
    const scan::ScanTexture texture = texture_path.empty() ? scan::ScanTexture::checkerboard(8) : scan::ScanTexture::from_png(texture_path);
    const std::string texture_name = texture_path.empty() ? "checkerboard 8x8" : texture_path;
    const body::Template& tmpl = ctx.model().body_template();

    std::vector<std::pair<std::filesystem::path, std::filesystem::path>> jobs;  // body file, output folder
    namespace fs = std::filesystem;
    if (fs::is_directory(input)) {
      const fs::path bodies = fs::path(input) / "bodies";
      if (!fs::is_directory(bodies)) throw_input(input + ": a population folder needs a bodies/ sub-folder");
      for (const auto& e : fs::directory_iterator(bodies))
        if (e.path().extension() == ".ply") jobs.emplace_back(e.path(), fs::path(out) / e.path().stem());
      std::sort(jobs.begin(), jobs.end());
      if (jobs.empty()) throw_input(bodies.string() + ": no .ply bodies");
    } else {
      jobs.emplace_back(input, out);
    }
    Progress progress("scan-sim", static_cast<long>(jobs.size()), !ctx.quiet && jobs.size() > 1);
    TextTable table({"body", "vertices", "triangles", "holes", "markers", "soles_missed", "crown_missed", "armpits_missed",
                     "thighs_missed", "seconds"});
    for (const auto& [body_path, dir] : jobs) {
      const mesh::Mesh body = mesh::read_mesh(body_path);
      if (body.vertex_count() != tmpl.vertex_count() || (body.triangles.rows() && body.triangles != tmpl.mesh.triangles))
        throw_input(body_path.string() + ": not in template topology (" + std::to_string(body.vertex_count()) + " vertices, " +
                    std::to_string(body.triangle_count()) + " triangles; the template has " + std::to_string(tmpl.vertex_count()) +
                    " and " + std::to_string(tmpl.mesh.triangle_count()) + ")");
      const bool placed = turn_deg != 0 || !shift.empty();
      const mesh::Points at = placed ? scan::place_body(body.positions, turn_deg, shift.empty() ? 0 : shift[0], shift.empty() ? 0 : shift[1])
                                     : body.positions;
      const scan::Scan s = scan::scan_body(at, tmpl, texture, o);
      scan::write_scan(s, o, dir, body_path.string(), texture_name);
      if (placed) {
        mesh::Mesh m = body;
        m.positions = at;
        m.normals.resize(0, 3);
        mesh::write_mesh(m, fs::path(dir) / "placed_body.ply");
      }
      std::vector<std::string> row = {body_path.stem().string(), std::to_string(s.stats.vertices), std::to_string(s.stats.triangles),
                                      std::to_string(s.stats.boundary_loops), std::to_string(s.markers.size())};
      for (const auto& r : s.stats.regions) row.push_back(fixed(100 * r.unobserved, 0) + "%");
      row.push_back(fixed(s.stats.seconds, 2));
      table.add_row(row);
      progress.tick();
    }
    progress.finish();
    if (!ctx.quiet) std::cout << table.render() << "wrote " << jobs.size() << " scan(s) under " << out << "\n";
  });
}

}  // namespace bodyspace::cli
