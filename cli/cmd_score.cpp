// bodyspace score FITTED.ply TRUTH.ply --scan SCAN.ply [--json]
#include <algorithm>
#include <iostream>

#include <nlohmann/json.hpp>

#include "common/errors.h"
#include "common/table.h"
#include "context.h"
#include "mesh/mesh_file.h"
#include "scan/coverage.h"
#include "scan/score.h"

namespace bodyspace::cli {

void attach_score(CLI::App& sub, Context& /*ctx*/) {
  static std::string fitted_path, truth_path, scan_path;
  static bool json = false;
  static double tolerance_mm = 7.0;
  sub.add_option("FITTED", fitted_path, "The fitted body, in template topology")->required();
  sub.add_option("TRUTH", truth_path, "The ground-truth body, in template topology")->required();
  sub.add_option("--scan", scan_path, "The scan the body was fitted to")->required();
  sub.add_option("--seen-mm", tolerance_mm, "A truth vertex counts as seen when the scan passes this close (and not on a rim)")
      ->capture_default_str();
  sub.add_flag("--json", json, "Print JSON instead of a table");
  static std::string heatmap;
  sub.add_option("--heatmap", heatmap, "Also write FITTED coloured by its error (blue 0, green 10 mm, red 20 mm and more) as .ply");
  sub.callback([] {
    const mesh::Mesh fitted = mesh::read_mesh(fitted_path), truth = mesh::read_mesh(truth_path), scan = mesh::read_mesh(scan_path);
    if (fitted.vertex_count() != truth.vertex_count())
      throw_input(fitted_path + ": has " + std::to_string(fitted.vertex_count()) + " vertices, " + truth_path + " has " +
                  std::to_string(truth.vertex_count()) + " (both must be in template topology)");
    const spatial::TriangleBvh bvh(scan.positions, scan.triangles);
    const auto observed = scan::observed_vertices(truth.positions, bvh, tolerance_mm / 1000.0);
    const scan::FitScore s = scan::score_fit(fitted.positions, truth.positions, observed, bvh);
    if (!heatmap.empty()) {
      mesh::Mesh m = fitted;
      m.colors.resize(m.vertex_count(), 3);
      for (int v = 0; v < m.vertex_count(); ++v) {
        const double e = std::min(1.0, (fitted.positions.row(v) - truth.positions.row(v)).norm() / 0.02);
        const double r = std::clamp(2 * e - 1, 0.0, 1.0), b = std::clamp(1 - 2 * e, 0.0, 1.0), g = 1 - r - b;
        m.colors.row(v) << static_cast<std::uint8_t>(255 * r), static_cast<std::uint8_t>(255 * g), static_cast<std::uint8_t>(255 * b);
      }
      mesh::write_mesh(m, heatmap);
    }
    const std::pair<const char*, const scan::ErrorStats*> rows[] = {
        {"all vertices", &s.all}, {"seen by the scan", &s.seen}, {"in holes", &s.holes}, {"fit to scan surface", &s.to_scan}};
    if (json) {
      nlohmann::ordered_json j;
      for (const auto& [name, e] : rows)
        j[name] = {{"count", e->count}, {"mean_mm", e->mean_mm}, {"median_mm", e->median_mm}, {"p95_mm", e->p95_mm}, {"max_mm", e->max_mm}};
      std::cout << j.dump(2) << "\n";
      return;
    }
    TextTable t({"error", "vertices", "mean_mm", "median_mm", "p95_mm", "max_mm"});
    for (const auto& [name, e] : rows)
      t.add_row({name, std::to_string(e->count), fixed(e->mean_mm, 2), fixed(e->median_mm, 2), fixed(e->p95_mm, 2), fixed(e->max_mm, 2)});
    std::cout << t.render();
  });
}

}  // namespace bodyspace::cli
