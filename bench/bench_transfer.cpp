// Texture and skeleton transfer on normal virtual scans (1 mm range noise, 5 mm marker
// noise, poses within 5 degrees) of 8 held-out people of both sexes: each scan fitted two
// ways -- the paper's registration from the template, and with a PCA model as the prior
// (its marker-only fit, then the registration without markers) -- and for each fit the
// correspondence error, the texture transfer's checker score (share of seen vertices on
// the right square), and the seconds; then the joint regressor's error on held-out bodies,
// reposing, and glTF export. The model: 200 other MakeHuman people, k = 40.
// Usage: bench_transfer [CASES]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "body/data_dir.h"
#include "body/population.h"
#include "match/body_rig.h"
#include "match/refine.h"
#include "match/scan_search.h"
#include "fit/registration_cache.h"
#include "fit/poor_regions.h"
#include "fit/registration.h"
#include "model/shape_model.h"
#include "scan/score.h"
#include "scan/virtual_scanner.h"
#include "spatial/triangle_bvh.h"
#include "transfer/gltf_export.h"
#include "transfer/makehuman_joints.h"
#include "transfer/repose.h"
#include "transfer/texture_transfer.h"

using namespace bodyspace;

namespace {
double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}
}  // namespace

int main(int argc, char** argv) {
  const int cases = argc > 1 ? std::atoi(argv[1]) : 8;
  body::MakeHuman model(body::find_makehuman_data());
  const auto& t = model.body_template();
  const auto poor = fit::default_poor_regions(model);

  auto t0 = std::chrono::steady_clock::now();
  body::PopulationOptions po;
  po.count = 200;
  po.seed = 21;
  po.pose_deg = 5;
  body::BodyMatrix train(po.count, 3 * t.vertex_count());
  for (int i = 0; i < po.count; ++i) {
    body::Person p = body::draw_person(po, i);
    train.row(i) = body::as_row(body::realise_person(model, p));
  }
  model::PcaOptions pca;
  pca.components = 40;
  const body::ShapeModel shape = model::build_model_in_place(train, pca);
  const match::ShapeSpace space{&shape.mean, &shape.components, &shape.variances};
  const body::BodyRig rig = match::make_rig(model.skeleton(), model.skin_weights(), transfer::default_joint_regressor(), t.vertex_count());
  const match::ArticulatedBody articulated(space, rig);
  std::printf("model: 200 bodies (poses within 5 degrees), k = 40, made in %.1f s\n\n", since(t0));
  std::printf("%-6s %-4s | %-34s | %-34s\n", "case", "sex", "registration from the template", "registration with the model prior");
  std::printf("%-6s %-4s | %7s %7s %7s %6s %5s | %7s %7s %7s %6s %5s\n", "", "", "mean", "p95", "toscan", "chk%", "s", "mean", "p95", "toscan",
              "chk%", "s");
  std::vector<double> means[2], p95s[2], checks[2], secs[2];
  for (int c = 0; c < cases; ++c) {
    body::PopulationOptions ho;
    ho.seed = 900 + static_cast<std::uint64_t>(c);
    ho.sex = c % 2 ? body::SexChoice::male : body::SexChoice::female;
    ho.pose_deg = 5;
    body::Person person = body::draw_person(ho, 0);
    const mesh::Points truth = body::realise_person(model, person);
    scan::ScanOptions so;
    so.set_seed(static_cast<std::uint64_t>(c) + 1);
    const scan::Scan s = scan::scan_body(truth, t, scan::ScanTexture::checkerboard(), so);
    const spatial::TriangleBvh bvh(s.mesh.positions, s.mesh.triangles);
    std::map<std::string, int> vertex;
    for (const auto& l : t.landmarks) vertex[l.name] = l.vertex;
    std::vector<int> ids;
    std::vector<Eigen::Vector3d> at;
    for (const auto& m : s.markers) ids.push_back(vertex.at(m.name)), at.push_back(m.position);
    mesh::Points fitted[2];
    double seconds[2];
    auto t1 = std::chrono::steady_clock::now();
    fit::RegistrationCache::Lease registration =
        fit::RegistrationCache::process().acquire({t.mesh.positions, t.mesh.triangles, t.landmarks, poor}, fit::FitOptions{});
    fitted[0] = registration->fit(s.mesh, s.markers).positions;
    seconds[0] = since(t1);
    t1 = std::chrono::steady_clock::now();
    {
      const fit::ScanTarget target(s.mesh);
      match::MatchOptions mo;
      mo.region_factor = registration->poor_region_factors();
      const match::BodyMatch start = match::match_scan(articulated, t.mesh.triangles, s.mesh, target, {ids, at}, mo);
      fitted[1] = match::refine(*registration, start.positions, s.mesh, target, s.markers).positions;
    }
    seconds[1] = since(t1);
    std::printf("%-6d %-4c |", c + 1, person.sex);
    for (int k = 0; k < 2; ++k) {
      const scan::FitScore score = scan::score_fit(fitted[k], truth, s.observed, bvh);
      const transfer::VertexColors colours = transfer::transfer_scan_colors(fitted[k], t.mesh.triangles, s.mesh);
      const double check = 100 * transfer::checker_score(colours, t.mesh.uvs, 8, t.seam_vertices);
      std::printf(" %7.2f %7.2f %7.2f %6.2f %5.1f %s", score.all.mean_mm, score.all.p95_mm, score.to_scan.mean_mm, check, seconds[k], k ? "" : "|");
      means[k].push_back(score.all.mean_mm), p95s[k].push_back(score.all.p95_mm), checks[k].push_back(check), secs[k].push_back(seconds[k]);
    }
    std::printf("\n");
  }
  for (int k = 0; k < 2; ++k)
    std::printf("%s: median mean error %.2f mm, median p95 %.2f mm, checker score min %.2f %% median %.2f %%, median %.1f s a fit\n",
                k ? "with the model prior" : "from the template   ", median(means[k]), median(p95s[k]),
                *std::min_element(checks[k].begin(), checks[k].end()), median(checks[k]), median(secs[k]));

  t0 = std::chrono::steady_clock::now();
  const auto held = transfer::makehuman_joint_set(model, 20, 777);
  const auto e = transfer::joint_errors(transfer::default_joint_regressor(), held);
  std::printf("\njoints of 20 held-out bodies: mean %.2f mm, p95 %.2f mm, max %.2f mm (%s); %zu joints (%.1f s)\n", e.mean_mm, e.p95_mm, e.max_mm,
              e.worst_joint.c_str(), e.joints, since(t0));
  const transfer::Pose tpose = transfer::read_bvh(model.location().path / "poses" / "tpose.bvh");
  const transfer::Pose bench = transfer::read_bvh(model.location().path / "poses" / "benchmark.bvh");
  int inverted_t = 0, inverted_b = 0;
  t0 = std::chrono::steady_clock::now();
  for (const auto& b : held.bodies) {
    inverted_t += transfer::repose_checked(b, t.mesh.triangles, tpose, "tpose", model.skeleton(), model.skin_weights(), transfer::default_joint_regressor()).inverted;
    inverted_b += transfer::repose_checked(b, t.mesh.triangles, bench, "benchmark", model.skeleton(), model.skin_weights(), transfer::default_joint_regressor()).inverted;
  }
  std::printf("reposing 20 bodies twice: %.2f s; faces inverted by the skinning: T-pose %.1f, benchmark pose %.1f a body (of %ld)\n", since(t0),
              inverted_t / 20.0, inverted_b / 20.0, static_cast<long>(t.mesh.triangles.rows()));
  t0 = std::chrono::steady_clock::now();
  const auto out = std::filesystem::temp_directory_path() / "bench_transfer.glb";
  transfer::write_glb(transfer::makehuman_gltf_body(model, held.bodies[0]), out);
  std::printf("a skinned .glb: %.3f s, %.2f MB\n", since(t0), static_cast<double>(std::filesystem::file_size(out)) / 1048576);
  std::filesystem::remove(out);
  return 0;
}
