// bodyspace fit --scan S.ply --markers M.csv [--template T] [--landmarks L] [--solver fast|lbfgsb]
//               [--schedule FILE] [--regions FILE] [--no-markers] [--fold-radius-mm R] [--no-flip-guard]
//               --out FITTED.ply [--report R.json]
#include <iostream>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "common/errors.h"
#include "common/file_util.h"
#include "common/table.h"
#include "context.h"
#include "fit/poor_regions.h"
#include "fit/registration.h"
#include "mesh/mesh_file.h"
#include "mesh/ply_io.h"

namespace bodyspace::cli {

void attach_fit(CLI::App& sub, Context& ctx) {
  static std::string scan_path, markers_path, template_path, landmarks_path, solver = "fast", schedule_path, regions_path, out,
                     report_path;
  static bool no_markers = false;
  static bool no_marker_warp = false;
  static double taper_mm = 5;
  static double fold_mm = 5;
  static bool no_flip_guard = false;
  sub.add_option("--scan", scan_path, "The scan (.ply/.obj, metres; PLY quality = confidence)")->required();
  sub.add_option("--markers", markers_path, "Markers, name,x,y,z in metres");
  sub.add_option("--template", template_path, "Template mesh (default: the MakeHuman body); with --no-markers, a body already close to the scan");
  sub.add_option("--landmarks", landmarks_path, "The markers' template vertices, name,vertex[,description] (default: the project's set)");
  sub.add_option("--solver", solver, "fast (sparse solves) or lbfgsb (the paper's optimiser)")->check(CLI::IsMember({"fast", "lbfgsb"}))->capture_default_str();
  sub.add_option("--schedule", schedule_path, "JSON schedule of (alpha, beta, gamma) stages (default: the paper's)");
  sub.add_option("--regions", regions_path, "Template vertex ids that scan poorly (default: fingers and ears)");
  sub.add_flag("--no-markers", no_markers, "Fit without markers, from a template that is already close");
  sub.add_option("--region-taper-mm", taper_mm, "Poor regions' data weight rises from 0 to 1 over this distance inside their border")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub.add_option("--fold-radius-mm", fold_mm,
                 "Inside poor regions, vertices this close in space share the smoothness term, so folds move as one (0: off)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub.add_flag("--no-flip-guard", no_flip_guard,
               "Keep the data term on vertices whose triangles flip (the paper's method; by default they are filled from the template)");
  sub.add_flag("--no-marker-warp", no_marker_warp,
               "Start from the paper's similarity alone, not a thin-plate warp of the template through the markers");
  sub.add_option("--out,-o", out, "The fitted body (.ply, template topology; quality = final data weight)")->required();
  sub.add_option("--report", report_path, "Write the per-stage report as JSON here");
  sub.callback([&ctx] {
    if (!no_markers && markers_path.empty()) throw_usage("--markers is required unless --no-markers is given");
    fit::FitOptions o;
    o.solver = solver == "lbfgsb" ? fit::SolverKind::lbfgsb : fit::SolverKind::fast;
    o.use_markers = !no_markers;
    o.marker_warp = !no_marker_warp;
    o.region_taper_m = taper_mm / 1000;
    o.fold_radius_m = fold_mm / 1000;
    if (no_flip_guard) o.flip_guard_rings = -1;
    if (!schedule_path.empty()) o.schedule = fit::Schedule::read(schedule_path);
    const mesh::Mesh scan = mesh::read_mesh(scan_path);
    const std::vector<scan::Marker> markers =
        markers_path.empty() ? std::vector<scan::Marker>{} : scan::parse_markers(read_file(markers_path), markers_path);
    mesh::Points positions;
    mesh::Triangles triangles;
    std::vector<body::Landmark> landmarks;
    std::vector<int> region;
    if (template_path.empty()) {
      body::MakeHuman& model = ctx.model();
      positions = model.body_template().mesh.positions;
      triangles = model.body_template().mesh.triangles;
      // A lab's own marker names apply to the MakeHuman template too (they were ignored here).
      landmarks = landmarks_path.empty() ? model.body_template().landmarks
                                         : body::parse_landmarks(read_file(landmarks_path), landmarks_path, static_cast<int>(positions.rows()));
      region = regions_path.empty() ? fit::default_poor_regions(model) : fit::read_region_file(regions_path, static_cast<int>(positions.rows()));
    } else {
      const mesh::Mesh t = mesh::read_mesh(template_path);
      positions = t.positions;
      triangles = t.triangles;
      if (!landmarks_path.empty()) landmarks = body::parse_landmarks(read_file(landmarks_path), landmarks_path, t.vertex_count());
      else if (t.vertex_count() == ctx.model().body_template().vertex_count()) landmarks = ctx.model().body_template().landmarks;
      else if (!no_markers) throw_usage("--template needs --landmarks (it is not in the MakeHuman template's topology)");
      if (!regions_path.empty()) region = fit::read_region_file(regions_path, t.vertex_count());
      else if (t.vertex_count() == ctx.model().body_template().vertex_count()) region = fit::default_poor_regions(ctx.model());
    }
    const bool show = !ctx.quiet && isatty(2);
    fit::FitControl control;
    control.on_progress = [&](const std::string& what) {
      if (show) std::cerr << "\rfit: " << what << "\033[K" << std::flush;
    };
    fit::Registration registration({positions, triangles, landmarks, region}, o);
    const fit::FitSummary r = registration.fit(scan, markers, control);
    if (show) std::cerr << "\r\033[K";
    mesh::Mesh fitted;
    fitted.positions = r.positions;
    fitted.triangles = triangles;
    fitted.confidence = r.data_weights.cast<float>();
    mesh::write_ply(fitted, out, {mesh::PlyFormat::binary_little_endian, false, "bodyspace fit"});
    if (!report_path.empty()) write_file_atomic(report_path, r.to_json().dump(2) + "\n");
    if (ctx.quiet) return;
    TextTable t({"stage", "alpha", "beta", "gamma", "iterations", "data", "smooth", "markers", "flipped", "seconds", "stopped"});
    int k = 0;
    for (const auto& s : r.stages)
      t.add_row({std::to_string(++k) + (s.stage.resolution == fit::Resolution::low ? " low" : " high"), fixed(s.stage.alpha, 1),
                 fixed(s.stage.beta, 1), fixed(s.stage.gamma, 1), std::to_string(s.iterations), fixed(s.terms.data, 1),
                 fixed(s.terms.smooth, 1), fixed(s.terms.markers, 1),
                 std::to_string(s.flipped_before_guard) + (s.flipped_before_guard != s.flipped ? " -> " + std::to_string(s.flipped) : ""),
                 fixed(s.seconds, 2), std::string(fit::to_string(s.termination))});
    std::cout << t.render() << "wrote " << out << " (" << r.positions.rows() << " vertices, " << r.vertices_filled()
              << " filled from the template) in " << fixed(r.seconds, 2) << " s\n";
  });
}

}  // namespace bodyspace::cli
