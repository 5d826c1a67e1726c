// Matching new people with the articulated shape model (issue 15): markerless fits, marker-only
// fits and the model as the prior of the registration, on scans of people from a generator no
// model and no tuning used, turned by any yaw and posed.
//
// The test people: MakeHuman bodies drawn with a fresh seed, whose individual detail comes from
// 8-15 random local modifiers (torso, hips, stomach, buttocks, arms, legs, neck: the training
// population uses a different set), posed on 17 joints of the full skeleton (the minor bones
// neck02, neck03 and both shoulder01 included, which the model's 21 major joints do not have),
// turned uniformly in +-180 degrees and shifted up to 0.3 m, then scanned with the scanner's defaults.
//
// Usage: bench_match [--train N] [--cases N] [--seed S] [--components K] [--model truth|fits] [--markerless-only 1]
//                    [--parts 1] [--soft-markers 0] [--write DIR]
//                    [--only rest10,posed9] [--fits-cache FILE]
//   --train: bodies per sex the model is built from (default 150)
//   --model truth: built from the generator's rest-pose bodies (what no user has);
//           fits: from the registration's fits of virtual scans of posed people (5 degrees), the
//           fits unposed (the pose-normalised model a user builds from their own database)
//           other-fits: from the registration's fits of scans of people of the other generator
//           (a survey drawn with seed S + 77777, poses up to 5 degrees), the fits unposed;
//           other-prior-fits: the same fitted with MakeHuman's shape space first (fit --prior
//           makehuman, import --prior makehuman), the model a user builds from such an import
//   --cases: scans per group, near rest (<= 5 degrees) and posed (10-15 degrees) (default 8)
//   --markerless-only 1: the markerless path alone (no template fit, no markers)
//   --parts 1: for each markerless fit, the error and the distance off the scan by body part
//   --soft-markers 0: the markerless refinement without the model's landmarks as soft markers
//   --write DIR: each case's truth, scan, markerless search and refined fit as PLY files in DIR
//   --only LIST: these cases alone (the same people and scans as in the whole run)
//   --fits-cache FILE: with --model fits, the training fits (before unposing) are read from
//           FILE.F and FILE.M when they hold fits of as many bodies, else fitted and written
//           there (the fits are most of the run's time and do not change with the rig or the
//           matching; delete the files when fit/ changes)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>
#include <string>

#include "app/parametric_fit.h"
#include "body/data_dir.h"
#include "body/other_generator.h"
#include "body/population.h"
#include "common/byte_order.h"
#include "common/file_util.h"
#include "common/parallel.h"
#include "common/random.h"
#include "common/stopwatch.h"
#include "fit/poor_regions.h"
#include "fit/registration.h"
#include "fit/registration_cache.h"
#include "match/body_pose.h"
#include "match/body_rig.h"
#include "match/refine.h"
#include "match/sampling.h"
#include "match/scan_search.h"
#include "mesh/geometry.h"
#include "mesh/mesh_file.h"
#include "model/shape_model.h"
#include "scan/virtual_scanner.h"
#include "transfer/joint_regressor.h"

using namespace bodyspace;

namespace {
struct Errors {
  double vertex_mm = 0, area_mm = 0;
};
Errors errors(const mesh::Points& a, const mesh::Points& truth, const Eigen::VectorXd& area) {
  const Eigen::VectorXd d = (a - truth).rowwise().norm();
  return {1000 * d.mean(), 1000 * d.dot(area) / area.sum()};
}
double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
// The training fits of one sex, a body a row, with each fit's mean vertex error (mm); cached
// in a file as the two sizes, the rows and the errors, little-endian.
struct TrainingFits {
  Eigen::MatrixXd rows;
  std::vector<double> errors;
};
std::string fits_file(const std::string& cache, char sex) { return cache + "." + sex; }
bool read_fits(const std::string& cache, char sex, Eigen::Index bodies, Eigen::Index cols, TrainingFits& out) {
  if (!std::filesystem::exists(fits_file(cache, sex))) return false;
  const std::string bytes = read_file(fits_file(cache, sex));
  std::size_t at = 0;
  if (bytes.size() != 8 * (2 + static_cast<size_t>(bodies * cols + bodies)) || read_le<std::int64_t>(bytes, at) != bodies ||
      read_le<std::int64_t>(bytes, at) != cols)
    return false;
  out.rows.resize(bodies, cols);
  for (Eigen::Index i = 0; i < out.rows.size(); ++i) out.rows.data()[i] = read_le<double>(bytes, at);
  out.errors.resize(static_cast<size_t>(bodies));
  for (double& e : out.errors) e = read_le<double>(bytes, at);
  return true;
}
void write_fits(const std::string& cache, char sex, const TrainingFits& f) {
  std::string bytes;
  append_le<std::int64_t>(bytes, f.rows.rows());
  append_le<std::int64_t>(bytes, f.rows.cols());
  for (Eigen::Index i = 0; i < f.rows.size(); ++i) append_le(bytes, f.rows.data()[i]);
  for (double e : f.errors) append_le(bytes, e);
  write_file_atomic(fits_file(cache, sex), bytes);
}
double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / static_cast<double>(v.size());
}

// The other generator (body/other_generator.h), turned and shifted.
struct TestPerson {
  char sex = 'F';
  mesh::Points truth;  // placed: turned and shifted
  double yaw_deg = 0, pose_max_deg = 0;
};
TestPerson other_person(body::MakeHuman& mh, std::uint64_t seed, int index, double pose_lo, double pose_hi) {
  body::OtherPersonOptions o;
  o.seed = seed;
  o.pose_min_deg = pose_lo;
  o.pose_max_deg = pose_hi;
  body::OtherPerson p = body::draw_other_person(mh, o, index);
  return {p.sex, std::move(p.truth), p.yaw_deg, p.pose_max_deg};
}

// Mean distance of a fitted body's vertices to the scan, over those within 2 cm of it and not
// over a hole's rim (what the fit could reach).
double off_scan_mm(const spatial::TriangleBvh& bvh, const mesh::Points& fitted) {
  double sum = 0;
  int n = 0;
  for (int v = 0; v < fitted.rows(); ++v) {
    const auto cp = bvh.closest_point(fitted.row(v).transpose(), 0.02);
    if (cp.found() && !cp.on_boundary) sum += cp.distance, ++n;
  }
  return n ? 1000 * sum / n : 20;
}

// Body parts by the rig joint that carries most of a vertex's skin weight.
std::vector<int> body_parts(const body::BodyRig& rig, std::vector<std::string>& names) {
  names = {"torso", "head", "arms", "hands", "legs", "feet"};
  auto part_of = [](const std::string& j) {
    if (j.rfind("neck", 0) == 0 || j == "head") return 1;
    if (j.rfind("upperarm", 0) == 0 || j.rfind("lowerarm", 0) == 0) return 2;
    if (j.rfind("wrist", 0) == 0) return 3;
    if (j.rfind("upperleg", 0) == 0 || j.rfind("lowerleg", 0) == 0) return 4;
    if (j.rfind("foot", 0) == 0) return 5;
    return 0;
  };
  std::vector<int> part = body::dominant_joints(rig);
  for (int& p : part) p = part_of(rig.joints[static_cast<size_t>(p)]);
  return part;
}

// "part err/off" for each part: mean vertex error (mm) and mean distance off the scan (mm).
std::string part_report(const std::vector<int>& part, const std::vector<std::string>& names, const mesh::Points& fitted,
                        const mesh::Points& truth, const spatial::TriangleBvh& bvh) {
  std::vector<double> err(names.size(), 0), off(names.size(), 0);
  std::vector<int> n(names.size(), 0), m(names.size(), 0);
  for (int v = 0; v < fitted.rows(); ++v) {
    const size_t p = static_cast<size_t>(part[static_cast<size_t>(v)]);
    err[p] += (fitted.row(v) - truth.row(v)).norm(), ++n[p];
    const auto cp = bvh.closest_point(fitted.row(v).transpose(), 0.02);
    if (cp.found() && !cp.on_boundary) off[p] += cp.distance, ++m[p];
  }
  std::string out;
  char buf[96];
  for (size_t p = 0; p < names.size(); ++p) {
    std::snprintf(buf, sizeof buf, " %s %.1f/%.2f", names[p].c_str(), 1000 * err[p] / std::max(1, n[p]), 1000 * off[p] / std::max(1, m[p]));
    out += buf;
  }
  return out;
}

struct Row {
  Errors templ, search, markerless, prior, markers_only;
  double scan_mm = 0, template_scan_mm = 0, markerless_s = 0, prior_s = 0, template_s = 0, markers_s = 0;
  bool success = false;
};
}  // namespace

int main(int argc, char** argv) {
  int train = 150, cases = 8, components = 30;
  std::string kind = "truth";
  std::uint64_t seed = 4242;
  bool markerless_only = false, parts = false, soft_markers = true;
  std::string write_dir, only, fits_cache;
  for (int a = 1; a + 1 < argc; a += 2) {
    if (!std::strcmp(argv[a], "--train")) train = std::atoi(argv[a + 1]);
    else if (!std::strcmp(argv[a], "--cases")) cases = std::atoi(argv[a + 1]);
    else if (!std::strcmp(argv[a], "--seed")) seed = std::strtoull(argv[a + 1], nullptr, 10);
    else if (!std::strcmp(argv[a], "--components")) components = std::atoi(argv[a + 1]);
    else if (!std::strcmp(argv[a], "--model")) kind = argv[a + 1];
    else if (!std::strcmp(argv[a], "--markerless-only")) markerless_only = std::atoi(argv[a + 1]) != 0;
    else if (!std::strcmp(argv[a], "--parts")) parts = std::atoi(argv[a + 1]) != 0;
    else if (!std::strcmp(argv[a], "--soft-markers")) soft_markers = std::atoi(argv[a + 1]) != 0;
    else if (!std::strcmp(argv[a], "--write")) write_dir = argv[a + 1];
    else if (!std::strcmp(argv[a], "--only")) only = "," + std::string(argv[a + 1]) + ",";
    else if (!std::strcmp(argv[a], "--fits-cache")) fits_cache = argv[a + 1];
  }
  body::MakeHuman mh(body::find_makehuman_data());
  const auto& tmpl = mh.body_template();
  const mesh::Triangles& tri = tmpl.mesh.triangles;
  const std::vector<int> region = fit::default_poor_regions(mh);
  const body::BodyRig rig = match::make_rig(mh.skeleton(), mh.skin_weights(), transfer::default_joint_regressor(), tmpl.vertex_count());
  std::vector<std::string> part_names;
  const std::vector<int> part = body_parts(rig, part_names);
  // The registration from the template with the scan's markers (threads 0: one a core), on a
  // registration prepared once (as the program's fits are: fit/registration_cache.h).
  const fit::RegistrationTemplate registration_template{tmpl.mesh.positions, tri, tmpl.landmarks, region};
  auto registration = [&](int threads, bool use_markers = true) {
    fit::FitOptions fo;
    fo.threads = threads;
    fo.use_markers = use_markers;
    return fit::RegistrationCache::process().acquire(registration_template, fo);
  };
  auto template_fit = [&](const scan::Scan& s, int threads) { return registration(threads)->fit(s.mesh, s.markers); };
  // The refinement's registration, as the program's (match::refinement_options).
  auto refinement = [&](bool use_markers, bool scan_markers) {
    fit::FitOptions fo;
    fo.use_markers = use_markers;
    return fit::RegistrationCache::process().acquire(registration_template, match::refinement_options(fo, scan_markers));
  };

  // Models per sex: from the generator's rest-pose bodies (truth), or from the registration's
  // fits of scans of posed people, unposed by their estimated poses (fits).
  SteadyTime t0 = now();
  std::map<char, body::ShapeModel> models;
  body::BodyRig estimation_rig = rig;
  body::set_shape_basis(estimation_rig, body::shape_directions(mh));
  // The other generator's training people (--model other-fits, other-prior-fits): a survey of
  // people no MakeHuman space holds, drawn once (about half of each sex), not turned.
  const bool other = kind == "other-fits" || kind == "other-prior-fits";
  std::vector<body::OtherPerson> survey;
  if (other) {
    survey.resize(static_cast<size_t>(2 * train + 40));
    body::OtherPersonOptions oo;
    oo.seed = seed + 77777;
    oo.turn = false;
    parallel_for(static_cast<std::int64_t>(survey.size()), 0,
                 [&](std::int64_t i, int) { survey[static_cast<size_t>(i)] = body::draw_other_person(mh, oo, static_cast<int>(i)); });
  }
  std::optional<app::MakeHumanPrior> makehuman_prior;
  if (kind == "other-prior-fits") makehuman_prior.emplace(mh, registration_template, "FM");
  for (char sex : {'F', 'M'}) {
    if (other) {
      std::vector<const body::OtherPerson*> people;
      for (const auto& p : survey)
        if (p.sex == sex && static_cast<int>(people.size()) < train) people.push_back(&p);
      if (static_cast<int>(people.size()) < train) {
        std::fprintf(stderr, "bench_match: the survey drew %zu people of sex %c, %d asked\n", people.size(), sex, train);
        return 2;
      }
      body::BodyMatrix X(train, 3 * tmpl.vertex_count());
      std::vector<double> errors(static_cast<size_t>(train), 0);
      parallel_for(train, 0, [&](std::int64_t i, int) {
        const body::OtherPerson& p = *people[static_cast<size_t>(i)];
        scan::ScanOptions so;
        so.set_seed(static_cast<std::uint64_t>(i) + 900);
        so.threads = 1;
        const scan::Scan s = scan::scan_body(p.truth, tmpl, scan::ScanTexture::checkerboard(), so);
        fit::FitOptions fo;
        fo.threads = 1;
        const mesh::Points fitted = makehuman_prior ? makehuman_prior->fit(fo, s.mesh, s.markers, sex).registration.positions : template_fit(s, 1).positions;
        errors[static_cast<size_t>(i)] = 1000 * (fitted - p.truth).rowwise().norm().mean();
        body::BodyPose pose = match::estimate_pose(estimation_rig, tmpl.mesh.positions, tri, fitted);
        X.row(i) = body::as_row(match::unpose(estimation_rig, fitted, pose, tmpl.mesh.positions));
      });
      model::PcaOptions pca;
      pca.components = components;
      models[sex] = model::build_model(X, pca);
      std::printf("  %c: %d fits of the other generator's people (%s), their mean vertex error %.2f mm (median over fits)\n", sex, train,
                  makehuman_prior ? "MakeHuman's space first" : "from the template", median(errors));
      continue;
    }
    body::PopulationOptions po;
    po.seed = 1;
    po.sex = sex == 'F' ? body::SexChoice::female : body::SexChoice::male;
    po.pose_deg = kind == "fits" ? 5 : 0;
    body::BodyMatrix X(train, 3 * tmpl.vertex_count());
    TrainingFits fits;
    const bool cached = kind == "fits" && !fits_cache.empty() && read_fits(fits_cache, sex, train, X.cols(), fits);
    if (kind == "fits" && !cached) fits.rows.resize(train, X.cols()), fits.errors.assign(static_cast<size_t>(train), 0);
    parallel_for(train, 0, [&](std::int64_t i, int) {
      body::Person p = body::draw_person(po, static_cast<int>(i));
      if (kind != "fits") {
        X.row(i) = body::as_row(body::realise_person(mh, p));
        return;
      }
      mesh::Points fitted;
      if (cached) {
        fitted = body::as_body(fits.rows.row(i).transpose());
      } else {
        const mesh::Points truth = body::realise_person(mh, p);
        scan::ScanOptions so;
        so.set_seed(static_cast<std::uint64_t>(i) + 500);
        so.threads = 1;
        const scan::Scan s = scan::scan_body(truth, tmpl, scan::ScanTexture::checkerboard(), so);
        fitted = template_fit(s, 1).positions;
        fits.errors[static_cast<size_t>(i)] = 1000 * (fitted - truth).rowwise().norm().mean();
        fits.rows.row(i) = body::as_row(fitted);
      }
      body::BodyPose pose = match::estimate_pose(estimation_rig, tmpl.mesh.positions, tri, fitted);
      X.row(i) = body::as_row(match::unpose(estimation_rig, fitted, pose, tmpl.mesh.positions));
    });
    if (kind == "fits" && !cached && !fits_cache.empty()) write_fits(fits_cache, sex, fits);
    const std::vector<double>& fit_errors = fits.errors;
    model::PcaOptions pca;
    pca.components = components;
    models[sex] = model::build_model(X, pca);
    if (kind == "fits") std::printf("  %c: %d fits, their mean vertex error %.2f mm (median over fits)\n", sex, train, median(fit_errors));
  }
  std::printf("%s models: %d bodies a sex, %d components, %.1f s\n",
              kind == "fits"       ? "fits-built (unposed)"
              : other              ? "fits-built of the other generator's people (unposed)"
                                   : "ground-truth",
              train,
              components, seconds_since(t0));

  for (int group = 0; group < 2; ++group) {
    const double lo = group == 0 ? 0 : 10, hi = group == 0 ? 5 : 15;
    std::vector<Row> rows;
    for (int i = 0; i < cases; ++i) {
      if (!only.empty() && only.find("," + std::string(group == 0 ? "rest" : "posed") + std::to_string(i) + ",") == std::string::npos) continue;
      const TestPerson person = other_person(mh, seed, group * 1000 + i, lo, hi);
      const body::ShapeModel& m = models.at(person.sex);
      const match::ShapeSpace space{&m.mean, &m.components, &m.variances};
      const match::ArticulatedBody body(space, rig);
      scan::ScanOptions so;
      so.set_seed(seed + static_cast<std::uint64_t>(group * 1000 + i));
      const scan::Scan s = scan::scan_body(person.truth, tmpl, scan::ScanTexture::checkerboard(), so);
      const Eigen::VectorXd area = match::vertex_areas(person.truth, tri);
      Row r;
      // The template fit with markers (the registration alone).
      SteadyTime t1 = now();
      fit::FitSummary tf;
      if (!markerless_only) {
        tf = template_fit(s, 0);
        r.template_s = seconds_since(t1);
        r.templ = errors(tf.positions, person.truth, area);
      }
      // Markerless: the search, then the registration from it with the model's landmarks as soft markers.
      // One scan target for the search and the registration after it, as the program has.
      t1 = now();
      const fit::ScanTarget target(s.mesh);
      fit::RegistrationCache::Lease refining = refinement(soft_markers, false);
      match::MatchOptions mo;
      mo.region_factor = refining->poor_region_factors();
      const match::BodyMatch found = match::match_scan(body, tri, s.mesh, target, {}, mo);
      const fit::FitSummary refined = match::refine(*refining, found.positions, s.mesh, target, {});
      r.markerless_s = seconds_since(t1);
      r.search = errors(found.positions, person.truth, area);
      r.markerless = errors(refined.positions, person.truth, area);
      const spatial::TriangleBvh scan_bvh(s.mesh.positions, s.mesh.triangles);
      r.scan_mm = off_scan_mm(scan_bvh, refined.positions);
      if (!markerless_only) r.template_scan_mm = off_scan_mm(scan_bvh, tf.positions);
      r.success = r.markerless.vertex_mm <= 10 && r.scan_mm <= 1.5;
      if (!write_dir.empty()) {
        const std::string stem = write_dir + "/" + (group == 0 ? "rest" : "posed") + std::to_string(i);
        std::filesystem::create_directories(write_dir);
        mesh::write_mesh(s.mesh, stem + "_scan.ply");
        for (const auto& [name, points] : {std::pair<const char*, const mesh::Points*>{"truth", &person.truth}, {"search", &found.positions},
                                           {"refined", &refined.positions}}) {
          mesh::Mesh out;
          out.positions = *points;
          out.triangles = tri;
          mesh::write_mesh(out, stem + "_" + name + ".ply");
        }
      }
      if (parts)
        std::printf("    parts (error/off mm), search:%s\n    refined:%s\n", part_report(part, part_names, found.positions, person.truth, scan_bvh).c_str(),
                    part_report(part, part_names, refined.positions, person.truth, scan_bvh).c_str());
      if (markerless_only) {
        std::printf("  %s %d (%c, yaw %+4.0f, pose %4.1f deg): markerless search %.1f, refined %.1f/%.1f mm, %.2f mm off the scan, yaw %+.0f, %.1fs %s\n",
                    group == 0 ? "rest" : "posed", i, person.sex, person.yaw_deg, person.pose_max_deg, r.search.vertex_mm, r.markerless.vertex_mm,
                    r.markerless.area_mm, r.scan_mm, found.yaw_deg, r.markerless_s, r.success ? "ok" : "FAIL");
        std::fflush(stdout);
        rows.push_back(r);
        continue;
      }
      // Markers: marker-only, and the model as the prior of the registration.
      match::MarkerTargets mt;
      for (const scan::Marker& mk : s.markers) {
        mt.vertices.push_back(tmpl.landmarks[static_cast<size_t>(tmpl.landmark_index(mk.name))].vertex);
        mt.positions.push_back(mk.position);
      }
      t1 = now();
      const match::BodyMatch mk_only = match::match_markers(body, mt, mo);
      r.markers_s = seconds_since(t1);
      r.markers_only = errors(mk_only.positions, person.truth, area);
      t1 = now();
      const fit::ScanTarget prior_target(s.mesh);
      fit::RegistrationCache::Lease prior_registration = refinement(true, true);  // as model fit-scan --markers refines
      const match::BodyMatch with = match::match_scan(body, tri, s.mesh, prior_target, mt, mo);
      const fit::FitSummary prior = match::refine(*prior_registration, with.positions, s.mesh, prior_target, s.markers);
      r.prior_s = seconds_since(t1);
      r.prior = errors(prior.positions, person.truth, area);
      std::printf("  %s %d (%c, yaw %+4.0f, pose %4.1f deg): template %.1f/%.1f mm (%.2f off) %.1fs | markerless search %.1f, refined %.1f/%.1f mm, "
                  "%.2f mm off the scan, yaw %+.0f, %.1fs %s | markers only %.1f mm %.2fs | prior %.1f/%.1f mm %.1fs\n",
                  group == 0 ? "rest" : "posed", i, person.sex, person.yaw_deg, person.pose_max_deg, r.templ.vertex_mm, r.templ.area_mm,
                  r.template_scan_mm, r.template_s, r.search.vertex_mm, r.markerless.vertex_mm, r.markerless.area_mm, r.scan_mm, found.yaw_deg, r.markerless_s,
                  r.success ? "ok" : "FAIL", r.markers_only.vertex_mm, r.markers_s, r.prior.vertex_mm, r.prior.area_mm, r.prior_s);
      std::fflush(stdout);
      rows.push_back(r);
    }
    auto col = [&](auto f) {
      std::vector<double> v;
      for (const Row& r : rows) v.push_back(f(r));
      return v;
    };
    int ok = 0, prior_ok = 0;
    for (const Row& r : rows) ok += r.success, prior_ok += r.prior.vertex_mm <= r.templ.vertex_mm + 0.3;
    std::printf("%s (%zu scans): markerless success %d/%zu, median %.1f mm (area-weighted %.1f), %.1f s | template fit mean %.1f mm "
                "(area %.1f), %.1f s | prior mean %.1f mm (area %.1f), no worse (+0.3) on %d/%zu, %.1f s | markers only mean %.1f mm, %.2f s\n",
                group == 0 ? "near rest" : "posed", rows.size(), ok, rows.size(), median(col([](const Row& r) { return r.markerless.vertex_mm; })),
                median(col([](const Row& r) { return r.markerless.area_mm; })), mean(col([](const Row& r) { return r.markerless_s; })),
                mean(col([](const Row& r) { return r.templ.vertex_mm; })), mean(col([](const Row& r) { return r.templ.area_mm; })),
                mean(col([](const Row& r) { return r.template_s; })), mean(col([](const Row& r) { return r.prior.vertex_mm; })),
                mean(col([](const Row& r) { return r.prior.area_mm; })), prior_ok, rows.size(), mean(col([](const Row& r) { return r.prior_s; })),
                mean(col([](const Row& r) { return r.markers_only.vertex_mm; })), mean(col([](const Row& r) { return r.markers_s; })));
  }
  return 0;
}
