// The registration benchmark of issue 4: scans of generated adults from the virtual
// scanner, fitted with the fast solver, scored against the ground truth. Normal cases
// (1 mm range noise, 5 mm marker noise, poses within 5 degrees) and harder ones (2 mm,
// 10 mm, 15 degrees, a thigh bridge, 3 markers missing). Pass --lbfgsb to also run the
// paper's optimiser on the first normal case (slow).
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

void run_case(body::MakeHuman& model, const Case& c, int index, fit::SolverKind solver, std::vector<double>& times,
              std::vector<double>& means, std::vector<double>& p95s) {
  body::PopulationOptions po;
  po.seed = 500 + static_cast<std::uint64_t>(index);
  po.sex = index % 2 ? body::SexChoice::male : body::SexChoice::female;
  po.pose_deg = c.pose_deg;
  body::Person person = body::draw_person(po, 0);
  const mesh::Points truth = body::realise_person(model, person);
  scan::ScanOptions so;
  so.set_seed(static_cast<std::uint64_t>(index) + 1);
  so.heads.noise_m = c.noise_mm / 1000;
  so.markers.placement_noise_m = c.marker_noise_mm / 1000;
  so.markers.drop = c.drop;
  so.bridge = c.bridge;
  const scan::Scan s = scan::scan_body(truth, model.body_template(), scan::ScanTexture::checkerboard(), so);
  fit::FitOptions fo;
  fo.solver = solver;
  // Experiments with other schedules without rebuilding: BODYSPACE_BENCH_SCHEDULE=FILE.json;
  // BODYSPACE_BENCH_NO_WARP=1 fits from the paper's similarity alone.
  if (const char* sched = std::getenv("BODYSPACE_BENCH_SCHEDULE")) fo.schedule = fit::Schedule::read(sched);
  if (std::getenv("BODYSPACE_BENCH_NO_WARP")) fo.marker_warp = false;
  if (const char* tp = std::getenv("BODYSPACE_BENCH_TAPER")) fo.region_taper_m = std::atof(tp);
  if (const char* u = std::getenv("BODYSPACE_BENCH_UNITS")) fo.units_per_metre = std::atof(u);
  if (const char* w = std::getenv("BODYSPACE_BENCH_WARP_SMOOTHING")) fo.marker_warp_smoothing = std::atof(w);
  fit::FitInput in;
  const auto& t = model.body_template();
  in.template_positions = &t.mesh.positions;
  in.template_triangles = &t.mesh.triangles;
  in.landmarks = &t.landmarks;
  in.scan = &s.mesh;
  in.markers = &s.markers;
  in.poor_region = fit::default_poor_regions(model);
  const fit::FitResult r = fit::fit_template(in, fo);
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
              "cp %.2f asm %.2f fact %.2f solve %.2f s | %d flipped | soles %.1f mm%s\n",
              c.name, person.id.c_str(), person.sex, person.measured.stature_m, r.seconds, score.all.mean_mm, score.all.p95_mm,
              score.seen.mean_mm, score.holes.mean_mm, score.to_scan.mean_mm, closest, assembly, factor, solve, flipped,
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
  std::printf("        by part (mean mm):");
  for (int k = 0; k < 6; ++k) std::printf(" %s %.1f (%d)", parts[k], part_n[k] ? 1000 * part_sum[k] / part_n[k] : 0.0, static_cast<int>(part_n[k]));
  int part_flipped[6] = {}, flipped_in_regions = 0;
  std::vector<char> in_region(static_cast<size_t>(t.vertex_count()), 0);
  for (int v : in.poor_region) in_region[static_cast<size_t>(v)] = 1;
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
  times.push_back(r.seconds);
  means.push_back(score.all.mean_mm);
  p95s.push_back(score.all.p95_mm);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}
}  // namespace

int main(int argc, char** argv) {
  bool with_lbfgsb = false;
  int normal_cases = 8, hard_cases = 3;
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--lbfgsb") == 0) with_lbfgsb = true;
    else if (std::strcmp(argv[a], "--cases") == 0 && a + 1 < argc) normal_cases = std::atoi(argv[++a]);
    else if (std::strcmp(argv[a], "--hard") == 0 && a + 1 < argc) hard_cases = std::atoi(argv[++a]);
    else {
      std::fprintf(stderr, "usage: bench_fit [--cases N (8)] [--hard N (3)] [--lbfgsb]\n");
      return 2;
    }
  }
  body::MakeHuman model(body::find_makehuman_data());
  const Case normal{"normal", 1, 5, 5, false, 0}, hard{"hard", 2, 10, 15, true, 3};
  std::vector<double> times, means, p95s;
  for (int i = 0; i < normal_cases; ++i) run_case(model, normal, i, fit::SolverKind::fast, times, means, p95s);
  std::printf("normal cases (fast solver): median time %.2f s; mean error median %.2f mm (max %.2f); p95 median %.2f mm (max %.2f)\n",
              median(times), median(means), *std::max_element(means.begin(), means.end()), median(p95s),
              *std::max_element(p95s.begin(), p95s.end()));
  std::vector<double> ht, hm, hp;
  for (int i = 0; i < hard_cases; ++i) run_case(model, hard, 100 + i, fit::SolverKind::fast, ht, hm, hp);
  if (with_lbfgsb) {
    std::vector<double> lt, lm, lp;
    run_case(model, normal, 0, fit::SolverKind::lbfgsb, lt, lm, lp);
  }
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  std::printf("peak memory (whole benchmark process): %.0f MB\n", static_cast<double>(ru.ru_maxrss) / 1024.0);
  return 0;
}
