// The registration benchmark of issue 4: scans of generated adults from the virtual
// scanner, fitted with the fast solver, scored against the ground truth. Normal cases
// (1 mm range noise, 5 mm marker noise, poses within 5 degrees) and harder ones (2 mm,
// 10 mm, 15 degrees, a thigh bridge, 3 markers missing). Pass --lbfgsb to also run the
// paper's optimiser on the first normal case (slow; --lbfgsb-cases N for more).
//
// Experiments without rebuilding, by environment: BODYSPACE_BENCH_SCHEDULE=FILE.json,
// _NO_WARP=1, _WARP_SMOOTHING, _TAPER (m), _UNITS, _FOLD_MM, _FLIP_RINGS (-1: guard off), _FLIP_ROUNDS,
// _TOLERANCE, _MIN_STEP_MM; the scans: _MARKER_NOISE_MM, _POSE_DEG, _FACETED=1 (scan the flat facets), _ORACLE=1 (the truth itself as the
// scan: no noise, no holes; what the method loses with perfect data); output: _STAGES=1
// (per-stage report), _DUMP=DIR (per-vertex errors as CSV, flipped triangles, the head as a
// PLY with flipped triangles red).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <sys/resource.h>

#include "body/data_dir.h"
#include "body/population.h"
#include "fit/poor_regions.h"
#include "fit/registration.h"
#include "mesh/geometry.h"
#include "mesh/ply_io.h"
#include "scan/score.h"
#include "scan/virtual_scanner.h"

using namespace bodyspace;

namespace {
struct Case {
  const char* name;
  double noise_mm, marker_noise_mm, pose_deg;
  bool bridge;
  int drop;
};

// Per-case figures the summary lines take medians and maxima of.
struct Figures {
  std::vector<double> times, means, p95s, seen, holes, to_scan, flipped_vs_template;
};

// BODYSPACE_BENCH_DUMP: per-vertex errors (CSV), the flipped triangles, and the head as a
// PLY with its flipped triangles red, for looking at.
void dump_case(const std::string& dir, const std::string& id, const body::Template& t, const mesh::Points& truth,
               const fit::FitSummary& r, const mesh::Points& vn, const std::vector<int>& part_of, const mesh::Points& nf,
               const mesh::Points& nt) {
  FILE* f = std::fopen((dir + "/" + id + ".csv").c_str(), "w");
  if (!f) {
    std::perror((dir + "/" + id + ".csv").c_str());
    return;
  }
  std::fprintf(f, "v,part,tx,ty,tz,fx,fy,fz,nx,ny,nz,w\n");
  for (int v = 0; v < t.vertex_count(); ++v)
    std::fprintf(f, "%d,%d,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.4f,%.4f,%.4f,%.3f\n", v, part_of[static_cast<size_t>(v)], truth(v, 0),
                 truth(v, 1), truth(v, 2), r.positions(v, 0), r.positions(v, 1), r.positions(v, 2), vn(v, 0), vn(v, 1), vn(v, 2),
                 r.data_weights(v));
  std::fclose(f);
  {  // the head, flipped triangles red, for looking at
    mesh::Mesh head;
    std::vector<int> map(static_cast<size_t>(t.vertex_count()), -1);
    std::vector<Eigen::Vector3i> faces;
    int nv = 0;
    for (Eigen::Index k = 0; k < nf.rows(); ++k) {
      bool in_head = true;
      for (int q = 0; q < 3; ++q) in_head = in_head && part_of[static_cast<size_t>(t.mesh.triangles(k, q))] == 0;
      if (!in_head) continue;
      for (int q = 0; q < 3; ++q)
        if (map[static_cast<size_t>(t.mesh.triangles(k, q))] < 0) map[static_cast<size_t>(t.mesh.triangles(k, q))] = nv++;
      faces.emplace_back(map[static_cast<size_t>(t.mesh.triangles(k, 0))], map[static_cast<size_t>(t.mesh.triangles(k, 1))],
                         map[static_cast<size_t>(t.mesh.triangles(k, 2))]);
    }
    head.positions.resize(nv, 3);
    head.colors = mesh::Colors::Constant(nv, 3, 200);
    for (int v = 0; v < t.vertex_count(); ++v)
      if (map[static_cast<size_t>(v)] >= 0) head.positions.row(map[static_cast<size_t>(v)]) = r.positions.row(v);
    head.triangles.resize(static_cast<Eigen::Index>(faces.size()), 3);
    for (size_t k = 0; k < faces.size(); ++k) head.triangles.row(static_cast<Eigen::Index>(k)) = faces[k].transpose();
    for (Eigen::Index k = 0; k < nf.rows(); ++k)
      if (nf.row(k).dot(nt.row(k)) < 0)
        for (int q = 0; q < 3; ++q)
          if (const int m = map[static_cast<size_t>(t.mesh.triangles(k, q))]; m >= 0) head.colors.row(m) << 255, 0, 0;
    mesh::write_ply(head, dir + "/" + id + "_head.ply");
  }
  f = std::fopen((dir + "/" + id + ".flipped").c_str(), "w");
  if (!f) return;
  for (Eigen::Index k = 0; k < nf.rows(); ++k)
    if (nf.row(k).dot(nt.row(k)) < 0)
      std::fprintf(f, "%d %d %d\n", t.mesh.triangles(k, 0), t.mesh.triangles(k, 1), t.mesh.triangles(k, 2));
  std::fclose(f);
}

// The options of every case, with the experiments' environment variables (see the top).
fit::FitOptions bench_options(fit::SolverKind solver) {
  fit::FitOptions fo;
  fo.solver = solver;
  // Experiments with other schedules without rebuilding: BODYSPACE_BENCH_SCHEDULE=FILE.json;
  // BODYSPACE_BENCH_NO_WARP=1 fits from the paper's similarity alone.
  if (const char* sched = std::getenv("BODYSPACE_BENCH_SCHEDULE")) fo.schedule = fit::Schedule::read(sched);
  if (std::getenv("BODYSPACE_BENCH_NO_WARP")) fo.marker_warp = false;
  if (const char* tp = std::getenv("BODYSPACE_BENCH_TAPER")) fo.region_taper_m = std::atof(tp);
  if (const char* fr = std::getenv("BODYSPACE_BENCH_FOLD_MM")) fo.fold_radius_m = std::atof(fr) / 1000;
  if (const char* fg = std::getenv("BODYSPACE_BENCH_FLIP_RINGS")) fo.flip_guard_rings = std::atoi(fg);
  if (const char* fr = std::getenv("BODYSPACE_BENCH_FLIP_ROUNDS")) fo.flip_guard_rounds = std::atoi(fr);
  if (const char* tol = std::getenv("BODYSPACE_BENCH_TOLERANCE")) fo.tolerance = std::atof(tol);
  if (const char* ms = std::getenv("BODYSPACE_BENCH_MIN_STEP_MM")) fo.min_step_m = std::atof(ms) / 1000;
  if (const char* u = std::getenv("BODYSPACE_BENCH_UNITS")) fo.units_per_metre = std::atof(u);
  if (const char* w = std::getenv("BODYSPACE_BENCH_WARP_SMOOTHING")) fo.marker_warp_smoothing = std::atof(w);
  return fo;
}

void run_case(body::MakeHuman& model, fit::Registration& registration, const Case& c, int index, Figures& out) {
  const auto& t = model.body_template();
  body::PopulationOptions po;
  po.seed = 500 + static_cast<std::uint64_t>(index);
  po.sex = index % 2 ? body::SexChoice::male : body::SexChoice::female;
  po.pose_deg = c.pose_deg;
  if (const char* pd = std::getenv("BODYSPACE_BENCH_POSE_DEG")) po.pose_deg = std::atof(pd);
  body::Person person = body::draw_person(po, 0);
  const mesh::Points truth = body::realise_person(model, person);
  scan::ScanOptions so;
  so.set_seed(static_cast<std::uint64_t>(index) + 1);
  so.heads.noise_m = c.noise_mm / 1000;
  so.markers.placement_noise_m = c.marker_noise_mm / 1000;
  if (const char* mn = std::getenv("BODYSPACE_BENCH_MARKER_NOISE_MM")) so.markers.placement_noise_m = std::atof(mn) / 1000;
  so.markers.drop = c.drop;
  so.bridge = c.bridge;
  if (std::getenv("BODYSPACE_BENCH_FACETED")) so.skin_segments = 1;  // the flat facets scanned, as before the skin
  scan::Scan s = scan::scan_body(truth, model.body_template(), scan::ScanTexture::checkerboard(), so);
  if (std::getenv("BODYSPACE_BENCH_ORACLE")) {  // the truth itself as the scan: what the method loses with perfect data
    s.mesh = mesh::Mesh();
    s.mesh.positions = truth;
    s.mesh.triangles = model.body_template().mesh.triangles;
    std::fill(s.observed.begin(), s.observed.end(), true);
  }
  const fit::FitSummary r = registration.fit(s.mesh, s.markers);
  if (std::getenv("BODYSPACE_BENCH_STAGES"))
    for (const auto& st : r.stages)
      std::printf("        stage %s (%g,%g,%g): %d iterations, %d factorisations, E %.4g (data %.4g smooth %.4g markers %.4g), %.2f s, %s; "
                  "flipped %d -> %d (%d masked)\n",
                  st.stage.resolution == fit::Resolution::low ? "low" : "high", st.stage.alpha, st.stage.beta, st.stage.gamma,
                  st.iterations, st.factorizations, st.energy, st.terms.data, st.terms.smooth, st.terms.markers, st.seconds,
                  std::string(fit::to_string(st.termination)).c_str(), st.flipped_before_guard, st.flipped, st.masked);
  const spatial::TriangleBvh scan_bvh(s.mesh.positions, s.mesh.triangles);
  const scan::FitScore score = scan::score_fit(r.positions, truth, s.observed, scan_bvh);
  double closest = 0, assembly = 0, factor = 0, solve = 0;
  for (const auto& st : r.stages) closest += st.closest_points_s, assembly += st.assembly_s, factor += st.factorize_s, solve += st.solve_s;
  bool finite = r.positions.allFinite();
  // Flipped triangles: fitted face normals pointing against the true body's.
  const mesh::Points nf = mesh::face_normals(r.positions, t.mesh.triangles), nt = mesh::face_normals(truth, t.mesh.triangles);
  int flipped = 0;
  for (Eigen::Index f = 0; f < nf.rows(); ++f) flipped += nf.row(f).dot(nt.row(f)) < 0;
  // Soles: a hole, filled from the template; how far the fitted soles lie from the true,
  // flat ones (vertical distance, mm).
  const mesh::Points vn = mesh::vertex_normals(truth, t.mesh.triangles);
  const double floor_y = truth.col(1).minCoeff();
  double sole = 0;
  int soles = 0;
  for (Eigen::Index v = 0; v < truth.rows(); ++v)
    if (truth(v, 1) < floor_y + 0.01 && vn(v, 1) < -0.9) sole += std::abs(r.positions(v, 1) - truth(v, 1)), ++soles;
  std::printf("%-7s %s %c %.2f m: %5.2f s | all mean %5.2f p95 %5.2f | seen %5.2f | holes %5.2f | to scan %4.2f mm | "
              "scan %.2f cp %.2f asm %.2f fact %.2f solve %.2f s | %d flipped | soles %.1f mm%s\n",
              c.name, person.id.c_str(), person.sex, person.measured.stature_m, r.seconds, score.all.mean_mm, score.all.p95_mm,
              score.seen.mean_mm, score.holes.mean_mm, score.to_scan.mean_mm, r.scan_preparation_s, closest, assembly, factor, solve, flipped,
              soles ? 1000 * sole / soles : 0.0, finite ? "" : "  NaN!");
  // Where the error lives: mean per body part (each vertex by its dominant bone).
  const auto& sw = model.skin_weights();
  const auto& bones = model.skeleton().bones;
  const char* parts[] = {"head", "torso", "arms", "hands", "legs", "feet"};
  double part_sum[6] = {}, part_n[6] = {};
  std::vector<int> part_of(static_cast<size_t>(t.vertex_count()));
  for (int v = 0; v < t.vertex_count(); ++v) {
    int best = -1;
    double bw = 0;
    for (int k = sw.offsets[static_cast<size_t>(v)]; k < sw.offsets[static_cast<size_t>(v) + 1]; ++k)
      if (sw.weight[static_cast<size_t>(k)] > bw) bw = sw.weight[static_cast<size_t>(k)], best = sw.bone[static_cast<size_t>(k)];
    const std::string b = best >= 0 ? bones[static_cast<size_t>(best)].name : "";
    auto has = [&](const char* w) { return b.find(w) != std::string::npos; };
    const int part = (has("head") || has("neck") || has("jaw") || has("eye") || has("tongue") || has("ear") || has("nose") ||
                      has("lip") || has("cheek") || has("brow") || has("temporal") || has("oris") || has("levator") ||
                      has("risorius") || has("mandible"))
                         ? 0
                     : (has("finger") || has("metacarpal") || has("hand") || has("wrist") || has("thumb")) ? 3
                     : (has("foot") || has("toe")) ? 5
                     : (has("arm") || has("clavicle") || has("shoulder")) ? 2
                     : (has("leg") || has("thigh") || has("calf") || has("knee")) ? 4
                                                                                   : 1;
    part_of[static_cast<size_t>(v)] = part;
    part_sum[part] += (r.positions.row(v) - truth.row(v)).norm();
    part_n[part] += 1;
  }
  if (const char* dump = std::getenv("BODYSPACE_BENCH_DUMP")) dump_case(dump, person.id, t, truth, r, vn, part_of, nf, nt);
  std::printf("        by part (mean mm):");
  for (int k = 0; k < 6; ++k) std::printf(" %s %.1f (%d)", parts[k], part_n[k] ? 1000 * part_sum[k] / part_n[k] : 0.0, static_cast<int>(part_n[k]));
  int part_flipped[6] = {}, flipped_in_regions = 0;
  std::vector<char> in_region(static_cast<size_t>(t.vertex_count()), 0);
  for (int v : registration.registration_template().poor_region) in_region[static_cast<size_t>(v)] = 1;
  for (Eigen::Index f = 0; f < nf.rows(); ++f)
    if (nf.row(f).dot(nt.row(f)) < 0) {
      ++part_flipped[part_of[static_cast<size_t>(t.mesh.triangles(f, 0))]];
      flipped_in_regions += in_region[static_cast<size_t>(t.mesh.triangles(f, 0))];
    }
  std::printf("\n        flipped by part:");
  for (int k = 0; k < 6; ++k) std::printf(" %s %d", parts[k], part_flipped[k]);
  const mesh::Points n0 = mesh::face_normals(t.mesh.positions, t.mesh.triangles);
  int fit_vs_template = 0, truth_vs_template = 0;
  for (Eigen::Index f = 0; f < nf.rows(); ++f) {
    fit_vs_template += nf.row(f).dot(n0.row(f)) < 0;
    truth_vs_template += nt.row(f).dot(n0.row(f)) < 0;
  }
  std::printf(" (%d in poor regions); against the template: fitted %d, truth %d\n", flipped_in_regions, fit_vs_template, truth_vs_template);
  out.times.push_back(r.seconds);
  out.means.push_back(score.all.mean_mm);
  out.p95s.push_back(score.all.p95_mm);
  out.seen.push_back(score.seen.mean_mm);
  out.holes.push_back(score.holes.mean_mm);
  out.to_scan.push_back(score.to_scan.mean_mm);
  out.flipped_vs_template.push_back(fit_vs_template);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}
}  // namespace

int main(int argc, char** argv) {
  bool with_lbfgsb = false;
  int normal_cases = 8, hard_cases = 3, lbfgsb_cases = 1;
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--lbfgsb") == 0) with_lbfgsb = true;
    else if (std::strcmp(argv[a], "--lbfgsb-cases") == 0 && a + 1 < argc) with_lbfgsb = true, lbfgsb_cases = std::atoi(argv[++a]);
    else if (std::strcmp(argv[a], "--cases") == 0 && a + 1 < argc) normal_cases = std::atoi(argv[++a]);
    else if (std::strcmp(argv[a], "--hard") == 0 && a + 1 < argc) hard_cases = std::atoi(argv[++a]);
    else {
      std::fprintf(stderr, "usage: bench_fit [--cases N (8)] [--hard N (3)] [--lbfgsb] [--lbfgsb-cases N (1)]\n");
      return 2;
    }
  }
  body::MakeHuman model(body::find_makehuman_data());
  const Case normal{"normal", 1, 5, 5, false, 0}, hard{"hard", 2, 10, 15, true, 3};
  auto summary = [](const char* what, const Figures& f) {
    if (f.times.empty()) return;
    std::printf("%s: median time %.2f s (max %.2f); mean error median %.2f mm (max %.2f); p95 median %.2f mm (max %.2f); "
                "seen %.2f, filled %.2f mm (medians); to scan median %.2f mm (max %.2f); flipped against the template: median %.0f, "
                "max %.0f\n",
                what, median(f.times), *std::max_element(f.times.begin(), f.times.end()), median(f.means),
                *std::max_element(f.means.begin(), f.means.end()), median(f.p95s), *std::max_element(f.p95s.begin(), f.p95s.end()),
                median(f.seen), median(f.holes), median(f.to_scan), *std::max_element(f.to_scan.begin(), f.to_scan.end()),
                median(f.flipped_vs_template), *std::max_element(f.flipped_vs_template.begin(), f.flipped_vs_template.end()));
  };
  const auto& t = model.body_template();
  const fit::RegistrationTemplate tmpl{t.mesh.positions, t.mesh.triangles, t.landmarks, fit::default_poor_regions(model)};
  // One registration serves every case, as an importer's worker keeps one: the times below
  // are per fit; its one-time preparation is printed once.
  fit::Registration fast(tmpl, bench_options(fit::SolverKind::fast));
  std::printf("registration prepared once (edges, coarse template, solver patterns): %.2f s\n", fast.preparation_seconds());
  Figures normal_fast, hard_fast, normal_lbfgsb;
  for (int i = 0; i < normal_cases; ++i) run_case(model, fast, normal, i, normal_fast);
  summary("normal cases (fast solver)", normal_fast);
  for (int i = 0; i < hard_cases; ++i) run_case(model, fast, hard, 100 + i, hard_fast);
  summary("hard cases (fast solver)", hard_fast);
  if (with_lbfgsb) {
    fit::Registration lbfgsb(tmpl, bench_options(fit::SolverKind::lbfgsb));
    for (int i = 0; i < lbfgsb_cases; ++i) run_case(model, lbfgsb, normal, i, normal_lbfgsb);
    summary("normal cases (L-BFGS-B)", normal_lbfgsb);
  }
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  std::printf("peak memory (whole benchmark process): %.0f MB\n", static_cast<double>(ru.ru_maxrss) / 1024.0);
  return 0;
}
