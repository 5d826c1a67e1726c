// bodyspace fit --scan S.ply --markers M.csv [--template T] [--landmarks L] [--solver fast|lbfgsb]
//               [--schedule FILE] [--regions FILE] [--no-markers] [--fold-radius-mm R] [--no-flip-guard]
//               [--prior none|makehuman [--sex F|M]] --out FITTED.ply [--report R.json]
#include <iostream>
#include <optional>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "app/parametric_fit.h"
#include "common/errors.h"
#include "common/file_util.h"
#include "common/table.h"
#include "context.h"
#include "fit/poor_regions.h"
#include "fit/registration.h"
#include "mesh/mesh_file.h"
#include "mesh/ply_io.h"

namespace bodyspace::cli {
namespace {

// What `bodyspace fit` is given: CLI11 writes the options here while it parses, the callback
// reads them when the command runs (so they live as long as the app).
struct FitArgs {
  std::string scan_path, markers_path, template_path, landmarks_path, solver = "fast", schedule_path, regions_path, out,
      report_path;
  bool no_markers = false;
  bool no_marker_warp = false;
  double taper_mm = 5;
  double fold_mm = 5;
  bool no_flip_guard = false;
  std::string prior = "none", sex;
};

// What is fitted to what: the scan, its markers and the template.
void add_fit_inputs(CLI::App& sub, FitArgs& a) {
  sub.add_option("--scan", a.scan_path, "The scan (.ply/.obj, metres; PLY quality = confidence)")->required();
  sub.add_option("--markers", a.markers_path, "Markers, name,x,y,z in metres");
  sub.add_option("--template", a.template_path, "Template mesh (default: the MakeHuman body); with --no-markers, a body already close to the scan");
  sub.add_option("--landmarks", a.landmarks_path, "The markers' template vertices, name,vertex[,description] (default: the project's set)");
  sub.add_option("--prior", a.prior,
                 "makehuman: first fit the person in MakeHuman's shape space of their sex (shape, pose, placement), then register "
                 "from that body (built once into the cache folder; needs --markers and the MakeHuman template); none: from the template")
      ->check(CLI::IsMember({"none", "makehuman"}))
      ->capture_default_str();
  sub.add_option("--sex", a.sex, "With --prior makehuman: F or M (default: both tried, the nearer kept)")->check(CLI::IsMember({"F", "M"}));
}

// How the fit runs: the solver, its schedule and the treatment of poor regions, flips and markers.
void add_fit_method_options(CLI::App& sub, FitArgs& a) {
  sub.add_option("--solver", a.solver, "fast (sparse solves) or lbfgsb (the paper's optimiser)")->check(CLI::IsMember({"fast", "lbfgsb"}))->capture_default_str();
  sub.add_option("--schedule", a.schedule_path, "JSON schedule of (alpha, beta, gamma) stages (default: the paper's)");
  sub.add_option("--regions", a.regions_path, "Template vertex ids that scan poorly (default: fingers and ears)");
  sub.add_flag("--no-markers", a.no_markers, "Fit without markers, from a template that is already close");
  sub.add_option("--region-taper-mm", a.taper_mm, "Poor regions' data weight rises from 0 to 1 over this distance inside their border")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub.add_option("--fold-radius-mm", a.fold_mm,
                 "Inside poor regions, vertices this close in space share the smoothness term, so folds move as one (0: off)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub.add_flag("--no-flip-guard", a.no_flip_guard,
               "Keep the data term on vertices whose triangles flip (the paper's method; by default they are filled from the template)");
  sub.add_flag("--no-marker-warp", a.no_marker_warp,
               "Start from the paper's similarity alone, not a thin-plate warp of the template through the markers");
}

void add_fit_outputs(CLI::App& sub, FitArgs& a) {
  sub.add_option("--out,-o", a.out, "The fitted body (.ply, template topology; quality = final data weight)")->required();
  sub.add_option("--report", a.report_path, "Write the per-stage report as JSON here");
}

// The fit's options from the command line (the schedule read from its file).
fit::FitOptions fit_options_of(const FitArgs& a) {
  fit::FitOptions o;
  o.solver = a.solver == "lbfgsb" ? fit::SolverKind::lbfgsb : fit::SolverKind::fast;
  o.use_markers = !a.no_markers;
  o.marker_warp = !a.no_marker_warp;
  o.region_taper_m = a.taper_mm / 1000;
  o.fold_radius_m = a.fold_mm / 1000;
  if (a.no_flip_guard) o.flip_guard_rings = -1;
  if (!a.schedule_path.empty()) o.schedule = fit::Schedule::read(a.schedule_path);
  return o;
}

// The template to fit: the MakeHuman body, or --template's mesh, with its landmarks and poor
// regions (the MakeHuman ones where the mesh has its topology).
fit::RegistrationTemplate fit_template_of(const FitArgs& a, Context& ctx) {
  fit::RegistrationTemplate tmpl;
  if (a.template_path.empty()) {
    body::MakeHuman& model = ctx.model();
    tmpl.positions = model.body_template().mesh.positions;
    tmpl.triangles = model.body_template().mesh.triangles;
    const int n = static_cast<int>(tmpl.positions.rows());
    // A lab's own marker names apply to the MakeHuman template too (they were ignored here).
    tmpl.landmarks = a.landmarks_path.empty() ? model.body_template().landmarks
                                              : body::parse_landmarks(read_file(a.landmarks_path), a.landmarks_path, n);
    tmpl.poor_region = a.regions_path.empty() ? fit::default_poor_regions(model) : fit::read_region_file(a.regions_path, n);
    return tmpl;
  }
  const mesh::Mesh t = mesh::read_mesh(a.template_path);
  tmpl.positions = t.positions;
  tmpl.triangles = t.triangles;
  if (!a.landmarks_path.empty()) tmpl.landmarks = body::parse_landmarks(read_file(a.landmarks_path), a.landmarks_path, t.vertex_count());
  else if (t.vertex_count() == ctx.model().body_template().vertex_count()) tmpl.landmarks = ctx.model().body_template().landmarks;
  else if (!a.no_markers) throw_usage("--template needs --landmarks (it is not in the MakeHuman template's topology)");
  if (!a.regions_path.empty()) tmpl.poor_region = fit::read_region_file(a.regions_path, t.vertex_count());
  else if (t.vertex_count() == ctx.model().body_template().vertex_count()) tmpl.poor_region = fit::default_poor_regions(ctx.model());
  return tmpl;
}

// The fit's stages as a table, and what was written.
void print_fit_summary(const fit::FitSummary& r, const std::string& out) {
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
}

void run_fit(const FitArgs& a, Context& ctx) {
  if (!a.no_markers && a.markers_path.empty()) throw_usage("--markers is required unless --no-markers is given");
  if (a.prior == "makehuman" && !a.template_path.empty()) throw_usage("--prior makehuman fits the MakeHuman template: leave out --template");
  if (a.prior != "makehuman" && !a.sex.empty()) throw_usage("--sex is the space of --prior makehuman; give --prior makehuman too");
  if (a.prior == "makehuman" && a.no_markers) throw_usage("--prior makehuman places the person by the scan's markers: leave out --no-markers");
  const fit::FitOptions o = fit_options_of(a);
  const mesh::Mesh scan = mesh::read_mesh(a.scan_path);
  const std::vector<scan::Marker> markers =
      a.markers_path.empty() ? std::vector<scan::Marker>{} : scan::parse_markers(read_file(a.markers_path), a.markers_path);
  const fit::RegistrationTemplate tmpl = fit_template_of(a, ctx);
  const bool show = !ctx.quiet && isatty(2);
  fit::FitControl control;
  control.on_progress = [&](const std::string& what) {
    if (show) std::cerr << "\rfit: " << what << "\033[K" << std::flush;
  };
  std::optional<app::ParametricFit> parametric;
  if (a.prior == "makehuman")
    parametric = app::fit_with_makehuman_space(ctx.model(), tmpl, o, scan, markers, a.sex.empty() ? '\0' : a.sex[0], control);
  const fit::FitSummary r = parametric ? parametric->registration : fit::Registration(tmpl, o).fit(scan, markers, control);
  if (show) std::cerr << "\r\033[K";
  if (parametric && !ctx.quiet)
    std::cout << "fitted in MakeHuman's shape space (" << (parametric->sex == 'F' ? "women" : "men") << "): that body "
              << fixed(1000 * parametric->start_scan_distance_m, 2) << " mm from the scan; the template registered from it ("
              << fixed(parametric->seconds, 2) << " s in all)\n";
  mesh::Mesh fitted;
  fitted.positions = r.positions;
  fitted.triangles = tmpl.triangles;
  fitted.confidence = r.data_weights.cast<float>();
  mesh::write_ply(fitted, a.out, {mesh::PlyFormat::binary_little_endian, false, "bodyspace fit"});
  if (!a.report_path.empty()) {
    nlohmann::json report = r.to_json();
    report["prior"] = a.prior;
    if (parametric)
      report["first_stage"] = {{"space", std::string("makehuman ") + parametric->sex}, {"scan_distance_m", parametric->start_scan_distance_m}};
    write_file_atomic(a.report_path, report.dump(2) + "\n");
  }
  if (!ctx.quiet) print_fit_summary(r, a.out);
}

}  // namespace

void attach_fit(CLI::App& sub, Context& ctx) {
  static FitArgs args;
  add_fit_inputs(sub, args);
  add_fit_method_options(sub, args);
  add_fit_outputs(sub, args);
  sub.callback([&ctx] { run_fit(args, ctx); });
}

}  // namespace bodyspace::cli
