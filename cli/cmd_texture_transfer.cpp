// bodyspace texture-transfer --scan S.ply --fitted F.ply --out COLOURED.ply [--texture-out T.png]
// [--size 1024] [--score-checker 8]: a scan's colours onto its fitted body, and baked.
#include <iostream>

#include "common/errors.h"
#include "common/image.h"
#include "common/table.h"
#include "context.h"
#include "mesh/mesh_file.h"
#include "transfer/texture_transfer.h"

namespace bodyspace::cli {

void attach_texture_transfer(CLI::App& app, Context& ctx) {
  static std::string scan_file, from_file, fitted_file, out, texture_out;
  static int size = 1024, squares = 0;
  static double max_mm = 10;
  app.add_option("--scan", scan_file, "The scan, with per-vertex colours (as bodyspace scan-sim writes it)")->check(CLI::ExistingFile);
  app.add_option("--from", from_file, "Instead of a scan: a coloured body in template topology, whose colours any body shares")
      ->check(CLI::ExistingFile);
  app.add_option("--fitted", fitted_file, "The body to colour (the scan's fitted body), in template topology")->required()->check(CLI::ExistingFile);
  app.add_option("--out,-o", out, "The fitted body with the scan's colours (.ply)")->required();
  app.add_option("--texture-out", texture_out, "Also bake the colours into a PNG in the template's UV space");
  app.add_option("--size", size, "Texture size in pixels")->capture_default_str();
  app.add_option("--max-mm", max_mm, "Farthest scan point a vertex takes its colour from")->capture_default_str();
  app.add_option("--score-checker", squares, "The scan's texture was the N x N checkerboard: score the transfer against it");
  app.callback([&ctx] {
    const auto& t = ctx.model().body_template();
    mesh::Mesh fitted = mesh::read_mesh(fitted_file);
    if (fitted.vertex_count() != t.vertex_count())
      throw_usage(fitted_file + ": " + std::to_string(fitted.vertex_count()) + " vertices; the template has " + std::to_string(t.vertex_count()) +
                  " (texture transfer needs a body in template topology)");
    if (scan_file.empty() == from_file.empty()) throw_usage("give --scan or --from");
    transfer::VertexColors c;
    if (!from_file.empty()) {
      // Bodies in template topology share the parameterisation: the colours go as they are.
      const mesh::Mesh from = mesh::read_mesh(from_file);
      if (from.vertex_count() != t.vertex_count() || !from.has_colors())
        throw_usage(from_file + ": a coloured body in template topology is needed (" + std::to_string(from.vertex_count()) + " vertices" +
                    (from.has_colors() ? ")" : ", no colours)"));
      c.colors = from.colors;
      c.seen.assign(static_cast<std::size_t>(t.vertex_count()), 1);
    } else {
      c = transfer::transfer_scan_colors(fitted.positions, t.mesh.triangles, mesh::read_mesh(scan_file), max_mm / 1000);
    }
    fitted.triangles = t.mesh.triangles;
    fitted.colors = c.colors;
    mesh::write_mesh(fitted, out);
    std::cout << "wrote " << out << ": " << c.seen_count() << " of " << fitted.vertex_count() << " vertices coloured from the " << (from_file.empty() ? "scan" : "body") << " ("
              << fixed(100.0 * static_cast<double>(c.seen_count()) / fitted.vertex_count(), 1) << " %), the rest from their neighbours\n";
    if (!texture_out.empty()) {
      write_png(transfer::bake_texture(c.colors, t.mesh.triangles, t.texcoords, t.corner_texcoords, size), texture_out);
      std::cout << "wrote " << texture_out << " (" << size << "x" << size << ")\n";
    }
    if (squares > 0)
      std::cout << "checker score: " << fixed(100 * transfer::checker_score(c, t.mesh.uvs, squares, t.seam_vertices), 2)
                << " % of the seen vertices (UV seams left out) on the right square\n";
  });
}

}  // namespace bodyspace::cli
