// The statistical engine of issue 6, on MakeHuman populations and virtual scans:
// PCA of 1000 bodies read from a database (k = 50) and its agreement with a dense SVD,
// synthesis of 10,000 bodies, feature analysis (stature asked for and got, +5 cm edits),
// marker-only fits of held-out bodies against the mean body, markerless fits of held-out
// scans against the marker-based fit, and the evaluation curves of a 300-body model
// (written as CSV and PNG under the folder given, default bench-model-out/).
// Usage: bench_model [OUT_DIR] [--quick]   (--quick: fewer bodies and cases)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include <Eigen/SVD>

#include "body/data_dir.h"
#include "body/measurements.h"
#include "body/population.h"
#include "common/file_util.h"
#include "common/image.h"
#include "match/body_rig.h"
#include "match/refine.h"
#include "match/scan_search.h"
#include "transfer/joint_regressor.h"
#include "fit/registration_cache.h"
#include "fit/poor_regions.h"
#include "fit/registration.h"
#include "mesh/geometry.h"
#include "model/evaluation.h"
#include "model/features.h"
#include "model/synthesis.h"
#include "render/evaluation_plot.h"
#include "scan/markers.h"
#include "scan/virtual_scanner.h"
#include "spatial/triangle_bvh.h"
#include "store/database.h"
#include "app/import.h"
#include "app/member_bodies.h"
#include "query/selection.h"
#include "store/models.h"
#include "app/template_record.h"

using namespace bodyspace;

namespace {
double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
double mean_error_mm(const mesh::Points& a, const mesh::Points& b) { return 1000 * (a - b).rowwise().norm().mean(); }
double p95_error_mm(const mesh::Points& a, const mesh::Points& b) {
  Eigen::VectorXd d = (a - b).rowwise().norm();
  std::sort(d.data(), d.data() + d.size());
  return 1000 * d(static_cast<Eigen::Index>(0.95 * static_cast<double>(d.size() - 1)));
}
// The fits' bodies as stored, in one matrix.
body::BodyMatrix stored_bodies(const store::Connection& db, const store::Selection& s) {
  return model::read_all(app::MemberBodies(db, s.template_id, s.fit_ids, false));
}
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}
}  // namespace

int main(int argc, char** argv) {
  std::filesystem::path out = "bench-model-out";
  bool quick = false;
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--quick") == 0) quick = true;
    else out = argv[a];
  }
  std::filesystem::create_directories(out);
  body::MakeHuman model(body::find_makehuman_data());
  const auto& tmpl = model.body_template();
  const int count = quick ? 200 : 1000;

  // The population, into a database.
  auto t0 = std::chrono::steady_clock::now();
  const std::filesystem::path pop = out / "population";
  std::filesystem::remove_all(pop);
  body::PopulationOptions po;
  po.count = count;
  po.seed = 1;
  po.pose_deg = 5;  // like the scans' subjects: people never stand exactly alike
  body::generate_population(model, po, pop);
  const std::filesystem::path db_path = out / "bench.bodydb";
  for (const char* s : {"", "-wal", "-shm"}) std::filesystem::remove(db_path.string() + s);
  store::Connection db = store::create_database(db_path);
  app::ImportOptions io;
  io.progress = false;
  app::import_manifest(db, pop / "manifest.csv", app::makehuman_template_record(model), io);
  std::printf("setup: %d bodies generated and imported in %.1f s\n", count, since(t0));

  // PCA of all of them, k = 50, reading included.
  t0 = std::chrono::steady_clock::now();
  store::Selection sel = store::read_selection(db, query::select_fit_ids(db.path(), ""), {"height", "weight"});
  body::BodyMatrix sel_bodies = stored_bodies(db, sel);
  const double read_s = since(t0);
  const body::BodyMatrix first200 = sel_bodies.topRows(200);  // for the SVD check below (outside the timing)
  t0 = std::chrono::steady_clock::now() - std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(read_s));
  model::PcaOptions pca;
  pca.components = 50;
  const body::ShapeModel m = model::build_model_in_place(sel_bodies, pca);
  std::printf("PCA of %ld bodies, k = 50: %.2f s (reading %.2f s, PCA %.2f s); the first 5 components hold %.1f %% of the variance\n",
              static_cast<long>(m.training_count), since(t0), read_s, since(t0) - read_s,
              100 * m.variances.head(5).sum() / m.total_variance);
  {
    // Against a dense SVD (of 200 bodies: the full one would take minutes).
    const body::BodyMatrix& some = first200;
    model::PcaOptions p20;
    p20.components = 20;
    const body::ShapeModel small = model::build_model(some, p20);
    Eigen::MatrixXd xc = some;
    xc.rowwise() -= xc.colwise().mean();
    const Eigen::BDCSVD<Eigen::MatrixXd> svd(xc, Eigen::ComputeThinV);
    double worst_eig = 0, worst_cos = 1;
    for (int i = 0; i < 20; ++i) {
      const double e = svd.singularValues()(i) * svd.singularValues()(i) / 199.0;
      worst_eig = std::max(worst_eig, std::abs(small.variances(i) - e) / e);
      worst_cos = std::min(worst_cos, std::abs(small.components.col(i).dot(svd.matrixV().col(i))));
    }
    std::printf("  against a dense SVD of 200 bodies (k = 20): eigenvalues within %.1e relative; |cos| between components >= %.9f\n",
                worst_eig, worst_cos);
  }

  // Synthesis of 10,000 bodies, in blocks of 1000 (all 10,000 at once would be 3.2 GB).
  t0 = std::chrono::steady_clock::now();
  double stature_sum = 0;
  body::BodyMatrix block_bodies;
  for (int block = 0; block < 10; ++block) {
    model::SynthesisOptions so;
    so.count = 1000;
    so.seed = 100 + static_cast<std::uint64_t>(block);
    so.truncate_sigma = 3;
    model::synthesize_into(m, model::sample_weights(m, so), block_bodies);
    stature_sum += block_bodies.col(1).sum();  // touch the result
  }
  std::printf("synthesis of 10,000 bodies (k = 50, truncated at 3 sigma): %.2f s\n", since(t0));

  // Feature analysis, per sex (as the paper does).
  for (const char* sex : {"F", "M"}) {
    const store::Selection s = store::read_selection(db, query::select_fit_ids(db.path(), std::string("sex = '") + sex + "'"), {"height", "weight"});
    const body::BodyMatrix s_bodies = stored_bodies(db, s);
    model::PcaOptions p40;
    p40.components = 40;
    const body::ShapeModel sm = model::build_model(s_bodies, p40);
    Eigen::MatrixXd w(s_bodies.rows(), 40);
    for (Eigen::Index i = 0; i < w.rows(); ++i) w.row(i) = sm.project(body::as_body(s_bodies.row(i).transpose())).transpose();
    const body::FeatureMap f = model::fit_feature_map(w, s.features, {"height", "weight"});
    double err = 0, worst = 0;
    int n = 0;
    for (double h = 1.55; h <= 1.951; h += 0.05)
      for (double bmi : {20.0, 25.0, 30.0}) {
        const Eigen::Vector2d feat(h, std::cbrt(bmi * h * h));
        const double got = body::measure(sm.body(model::weights_for(f, feat)), tmpl.mesh.triangles).stature_m;
        err += std::abs(got - h);
        worst = std::max(worst, std::abs(got - h));
        ++n;
      }
    std::vector<double> moves;
    const Eigen::VectorXd dp = model::delta_weights(f, Eigen::Vector2d(0.05, 0));
    for (int i = 0; i < 20; ++i) {
      const mesh::Points b = body::as_body(s_bodies.row(i).transpose());
      const mesh::Points e = b + body::as_body(sm.components * dp);
      moves.push_back(100 * (body::measure(e, tmpl.mesh.triangles).stature_m - body::measure(b, tmpl.mesh.triangles).stature_m));
    }
    std::printf("features (%s, %ld bodies, k = 40): R^2 height %.3f, cbrt(weight) %.3f; stature asked 1.55-1.95 m x BMI 20/25/30: "
                "mean error %.2f cm (worst %.2f); +5 cm edits moved stature by %.2f-%.2f cm (median %.2f)\n",
                sex, static_cast<long>(s_bodies.rows()), f.r2(0), f.r2(1), 100 * err / n, 100 * worst,
                *std::min_element(moves.begin(), moves.end()), *std::max_element(moves.begin(), moves.end()), median(moves));
  }

  // Marker-only fits of held-out bodies (new seeds), markers with 5 mm noise along the skin:
  // with all 116 landmarks, and with 70 of them spread over the list (the paper had ~70).
  const match::ShapeSpace space{&m.mean, &m.components, &m.variances};
  const body::BodyRig rig = match::make_rig(model.skeleton(), model.skin_weights(), transfer::default_joint_regressor(), tmpl.vertex_count());
  const match::ArticulatedBody articulated(space, rig);
  for (const size_t use : {tmpl.landmarks.size(), size_t{70}}) {
    std::vector<double> fit_mean, fit_p95, mean_mean;
    const mesh::Points mean_body = m.body(Eigen::VectorXd::Zero(0));
    body::PopulationOptions held;
    held.seed = 9001;
    std::vector<body::Landmark> chosen;
    for (size_t j = 0; j < use; ++j) chosen.push_back(tmpl.landmarks[j * tmpl.landmarks.size() / use]);
    for (int i = 0; i < (quick ? 5 : 20); ++i) {
      body::Person person = body::draw_person(held, i);
      const mesh::Points truth = body::realise_person(model, person);
      const spatial::TriangleBvh bvh(truth, tmpl.mesh.triangles);
      scan::MarkerOptions mo;
      mo.seed = static_cast<std::uint64_t>(i) + 1;
      const auto markers = scan::place_markers(truth, mesh::vertex_normals(truth, tmpl.mesh.triangles), chosen, bvh, mo);
      std::vector<int> ids;
      std::vector<Eigen::Vector3d> pos;
      for (const auto& mk : markers) {
        ids.push_back(tmpl.landmarks[static_cast<size_t>(tmpl.landmark_index(mk.name))].vertex);
        pos.push_back(mk.position);
      }
      const match::BodyMatch r = match::match_markers(articulated, {ids, pos}, {});
      fit_mean.push_back(mean_error_mm(r.positions, truth));
      fit_p95.push_back(p95_error_mm(r.positions, truth));
      mean_mean.push_back(mean_error_mm(mean_body, truth));
    }
    std::printf("marker-only fits of %zu held-out bodies (%zu markers, 5 mm noise): mean error median %.1f mm (p95 median %.1f); "
                "the mean body: %.1f mm; ratio %.2f\n",
                fit_mean.size(), use, median(fit_mean), median(fit_p95), median(mean_mean), median(fit_mean) / median(mean_mean));
  }

  // Markerless fits of held-out virtual scans, against the marker-based fit of the same scans.
  {
    std::vector<double> pca_only, markerless, with_markers;
    int ok = 0, cases = quick ? 2 : 10;
    body::PopulationOptions held;
    held.seed = 9002;
    held.pose_deg = 5;
    const std::vector<int> region = fit::default_poor_regions(model);
    double seconds = 0;
    for (int i = 0; i < cases; ++i) {
      body::Person person = body::draw_person(held, i);
      const mesh::Points truth = body::realise_person(model, person);
      scan::ScanOptions so;
      so.set_seed(static_cast<std::uint64_t>(i) + 1);
      const scan::Scan s = scan::scan_body(truth, tmpl, scan::ScanTexture::checkerboard(), so);
      const auto t1 = std::chrono::steady_clock::now();
      fit::RegistrationCache::Lease registration =
          fit::RegistrationCache::process().acquire({tmpl.mesh.positions, tmpl.mesh.triangles, tmpl.landmarks, region}, fit::FitOptions{});
      const fit::ScanTarget target(s.mesh);
      match::MatchOptions mo;
      mo.region_factor = registration->poor_region_factors();
      const match::BodyMatch r = match::match_scan(articulated, tmpl.mesh.triangles, s.mesh, target, {}, mo);
      const fit::FitSummary refined = match::refine(*registration, r.positions, s.mesh, target, {});
      seconds += since(t1);
      const fit::FitSummary marker_fit = registration->fit(s.mesh, s.markers);
      pca_only.push_back(mean_error_mm(r.positions, truth));
      markerless.push_back(mean_error_mm(refined.positions, truth));
      with_markers.push_back(mean_error_mm(marker_fit.positions, truth));
      // Success: no limb went astray (no vertex farther than 10 cm from the truth).
      ok += (refined.positions - truth).rowwise().norm().maxCoeff() < 0.10;
      std::printf("  scan %d: PCA search %.1f mm, refined %.1f mm; marker-based fit %.1f mm\n", i, pca_only.back(), markerless.back(),
                  with_markers.back());
    }
    std::printf("markerless fits of %d held-out scans: %d succeeded (every vertex within 10 cm); mean error median %.1f mm after the PCA "
                "search, %.1f mm refined; marker-based %.1f mm; ratio %.2f; %.1f s a fit\n",
                cases, ok, median(pca_only), median(markerless), median(with_markers), median(markerless) / median(with_markers),
                seconds / cases);
  }

  // Evaluation curves of a 300-body model.
  {
    t0 = std::chrono::steady_clock::now();
    const store::Selection s = store::read_selection(db, query::select_fit_ids(db.path(), "subject_id <= 300"), {});
    const body::BodyMatrix s_bodies = stored_bodies(db, s);
    model::EvaluationOptions eo;
    eo.max_components = 40;
    const model::Evaluation e = model::evaluate_model(s_bodies, eo);
    write_file_atomic(out / "evaluation.csv", model::evaluation_csv(e));
    write_png(render::plot_evaluation(e), out / "evaluation.png");
    std::printf("evaluation of %ld bodies (k = 1..40) in %.1f s: compactness k=5 %.3f, k=20 %.3f; generalisation k=5 %.2f mm, k=20 %.2f mm, "
                "k=40 %.2f mm; specificity k=5 %.2f mm, k=20 %.2f mm -> %s\n",
                static_cast<long>(s_bodies.rows()), since(t0), e.compactness[4], e.compactness[19], e.generalisation_mm[4],
                e.generalisation_mm[19], e.generalisation_mm[39], e.specificity_mm[4], e.specificity_mm[19],
                (out / "evaluation.png").string().c_str());
  }
  (void)stature_sum;
  return 0;
}
