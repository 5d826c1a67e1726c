// The measurement benchmark of issue 18: how far bodyspace's measurements of a fitted scan
// lie from the same measurements of the true body, per measurement.
//
// - near rest: generated adults (poses within 5 degrees, seeds 7000+), scanned by the virtual
//   scanner (1 mm noise, 5 mm marker noise), fitted by the registration;
// - posed: the same with 10-15 degree poses (seeds 8000+), reported only;
// - repeat: each near-rest body scanned again with another scanner seed and fitted again;
//   the two fits' measurements compared.
// Seeds and settings are not those of any test or of the definitions' tuning (bench_fit's
// 500+ and the template), so the figures are not fitted to them.
//
// - synthesis (--synthesis N): made to measure. A model of N fits (seeds 9000+, the
//   database's own kind of bodies, not the generator's truth) with the features stature,
//   chest, waist, hip and inside leg, measured on the fits; requests are the true measurements
//   of 40 other people (seeds 9500+) inside the training fits' 5-95 % range on every feature;
//   each request is made as the average person with them and as 3 people drawn around it,
//   each measured again and moved by the feature map until it has them (app/measured_features.h,
//   what synthesize() does); reported: R^2 per feature, the error per request, the share within 1 cm.
// usage: bench_measure [--cases N (16)] [--posed N (8)] [--seeds S (7000)] [--no-repeat] [--csv FILE] [--cache DIR] [--schedule FILE] [--synthesis N (0)]
// (--seeds 7300: people the definitions were not tuned on; 7000 is the set their changes were tried on)
// (--cache keeps the fits in DIR and reuses them: for trying changes to the definitions)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "anthropometry/iso_20685.h"
#include "anthropometry/measurer.h"
#include "app/measured_features.h"
#include "app/standard_posture.h"
#include "app/template_record.h"
#include "match/body_pose.h"
#include "body/data_dir.h"
#include "body/population.h"
#include "fit/poor_regions.h"
#include "fit/registration.h"
#include "mesh/mesh_file.h"
#include "mesh/ply_io.h"
#include "model/features.h"
#include "model/shape_model.h"
#include "model/synthesis.h"
#include "scan/virtual_scanner.h"

using namespace bodyspace;

namespace {

struct Column {
  std::vector<double> diffs;  // mm, fit - truth
};

const char* cache_dir = nullptr;  // --cache DIR: fits kept between runs (for trying definitions)

mesh::Points fit_scan(body::MakeHuman& model, fit::Registration& r, const mesh::Points& truth, std::uint64_t scan_seed) {
  const std::string cached = cache_dir ? std::string(cache_dir) + "/fit_" + std::to_string(scan_seed) + ".ply" : "";
  if (cache_dir && std::filesystem::exists(cached)) return mesh::read_mesh(cached).positions;
  scan::ScanOptions so;
  so.set_seed(scan_seed);
  so.heads.noise_m = 0.001;
  so.markers.placement_noise_m = 0.005;
  const scan::Scan s = scan::scan_body(truth, model.body_template(), scan::ScanTexture::checkerboard(), so);
  mesh::Points fitted = r.fit(s.mesh, s.markers).positions;
  if (cache_dir) {
    mesh::Mesh m;
    m.positions = fitted;
    m.triangles = model.body_template().mesh.triangles;
    mesh::write_ply(m, cached);
  }
  return fitted;
}

void add(std::vector<Column>& cols, const std::vector<double>& a, const std::vector<double>& b) {
  for (std::size_t i = 0; i < cols.size(); ++i)
    if (std::isfinite(a[i]) && std::isfinite(b[i])) cols[i].diffs.push_back(1000 * (a[i] - b[i]));
}

// A table of differences in mm, with ISO 20685-1's verdict: the 95 % interval of the mean
// difference within the allowance of the measurement's class (anthropometry/iso_20685.h).
void report(const char* title, const anthropometry::Measurer& m, const std::vector<Column>& cols, const std::vector<double>& mean_truth) {
  std::printf("\n%s\n%-18s %8s %8s %8s %8s %6s %9s %7s %6s %4s\n", title, "measurement", "mean|d|", "bias", "p90|d|", "max|d|", "n", "truth",
              "ci95", "allow", "ISO");
  int passing = 0, judged = 0;
  for (std::size_t i = 0; i < cols.size(); ++i) {
    std::vector<double> a;
    double bias = 0;
    for (double d : cols[i].diffs) a.push_back(std::abs(d)), bias += d;
    std::sort(a.begin(), a.end());
    double mean = 0;
    for (double d : a) mean += d;
    const double n = static_cast<double>(a.size());
    const double allowance = anthropometry::iso_allowance_m(anthropometry::iso_class(m.definitions()[i]));
    double half = NAN;
    const char* verdict = "-";
    if (a.size() >= 2) {
      std::vector<double> metres;
      for (double d : cols[i].diffs) metres.push_back(d / 1000);
      const anthropometry::Agreement g = anthropometry::agreement(metres);
      half = 1000 * g.ci95_half_m;
      verdict = g.within(allowance) ? "yes" : "no";
      ++judged, passing += g.within(allowance);
    }
    std::printf("%-18s %8.2f %8.2f %8.2f %8.2f %6zu %9.1f %7.2f %6.0f %4s\n", m.definitions()[i].name.c_str(), n ? mean / n : NAN, n ? bias / n : NAN,
                n ? a[static_cast<std::size_t>(0.9 * (n - 1))] : NAN, n ? a.back() : NAN, a.size(), 1000 * mean_truth[i], half, 1000 * allowance,
                verdict);
  }
  std::printf("ISO 20685-1: %d of %d within (the 95 %% interval of the bias within the allowance)\n", passing, judged);
}

mesh::Points drawn_person(body::MakeHuman& model, std::uint64_t seed, bool male) {
  body::PopulationOptions po;
  po.seed = seed;
  po.sex = male ? body::SexChoice::male : body::SexChoice::female;
  po.pose_deg = 5;
  body::Person person = body::draw_person(po, 0);
  return body::realise_person(model, person);
}

void run_synthesis(body::MakeHuman& model, fit::Registration& registration, const anthropometry::Measurer& measurer, int count) {
  const std::vector<std::string> names = {"stature", "chest_girth", "waist_girth", "hip_girth", "crotch_height"};
  body::BodyMatrix fits(count, 3 * model.body_template().vertex_count());
  Eigen::MatrixXd features(count, static_cast<Eigen::Index>(names.size()));
  for (int i = 0; i < count; ++i) {
    const mesh::Points truth = drawn_person(model, 9000 + static_cast<std::uint64_t>(i), i % 2);
    const mesh::Points fit = fit_scan(model, registration, truth, 9000 + 100000 + static_cast<std::uint64_t>(i));
    fits.row(i) = body::as_row(fit);
    const auto v = measurer.measure_some(fit, names);
    for (std::size_t j = 0; j < names.size(); ++j) features(i, static_cast<Eigen::Index>(j)) = v[j];
    std::fprintf(stderr, "training fit %d/%d\n", i + 1, count);
  }
  model::PcaOptions po;
  po.components = std::min(30, count - 1);
  Eigen::MatrixXd training;
  body::BodyMatrix copy = fits;
  const body::ShapeModel m = model::build_model_in_place(copy, po, &training);
  std::vector<std::string> columns;
  for (const auto& n : names) columns.push_back(n + "_m");
  const body::FeatureMap f = model::fit_feature_map(training, features, columns);
  const auto which = app::measured_features(f);
  // The training fits' 5-95 % range of each feature.
  Eigen::VectorXd lo(features.cols()), hi(features.cols());
  for (Eigen::Index j = 0; j < features.cols(); ++j) {
    std::vector<double> c(features.col(j).data(), features.col(j).data() + features.rows());
    std::sort(c.begin(), c.end());
    lo(j) = c[static_cast<std::size_t>(0.05 * static_cast<double>(c.size() - 1))];
    hi(j) = c[static_cast<std::size_t>(0.95 * static_cast<double>(c.size() - 1))];
  }
  std::printf("\nsynthesis: a model of %d fits, %d components; features and their R^2 (predicted from the weights):", count, m.component_count());
  for (std::size_t j = 0; j < names.size(); ++j) std::printf(" %s %.3f", names[j].c_str(), f.r2(static_cast<Eigen::Index>(j)));
  std::printf("\n%-12s %-6s %s\n", "request", "body", "error per feature, mm (stature chest waist hip inside-leg); rounds; before the loop");
  int requests = 0, bodies = 0, within = 0, within_before = 0, rounds = 0, skipped = 0;
  std::vector<double> worst_per_feature(names.size(), 0), sum_per_feature(names.size(), 0);
  for (int r = 0; r < 40; ++r) {
    const mesh::Points truth = drawn_person(model, 9500 + static_cast<std::uint64_t>(r), r % 2);
    const auto asked_values = measurer.measure_some(truth, names);
    Eigen::VectorXd asked(static_cast<Eigen::Index>(names.size()));
    bool inside = true;
    for (std::size_t j = 0; j < names.size(); ++j) {
      asked(static_cast<Eigen::Index>(j)) = asked_values[j];
      inside = inside && asked_values[j] >= lo(static_cast<Eigen::Index>(j)) && asked_values[j] <= hi(static_cast<Eigen::Index>(j));
    }
    if (!inside) {
      ++skipped;
      continue;
    }
    ++requests;
    model::SynthesisOptions so;
    so.seed = 77 + static_cast<std::uint64_t>(r);
    model::WeightSampler sampler(m, f, asked, so);
    for (int b = 0; b < 4; ++b) {
      Eigen::VectorXd w = model::weights_for(f, asked);
      if (b > 0) {
        w.resize(sampler.components());
        sampler.next(w);
      }
      const auto before = measurer.measure_some(m.body(w), names);
      const app::Conformed c = app::conform_to_measurements(m, f, measurer, which, asked, w);
      double worst = 0, worst_before = 0;
      std::printf("%-12d %-6s", r, b == 0 ? "mean" : "drawn");
      for (std::size_t j = 0; j < names.size(); ++j) {
        const double e = std::abs(c.missed[j]);
        worst = std::max(worst, e), worst_before = std::max(worst_before, std::abs(before[j] - asked(static_cast<Eigen::Index>(j))));
        worst_per_feature[j] = std::max(worst_per_feature[j], e), sum_per_feature[j] += e;
        std::printf(" %5.1f", 1000 * e);
      }
      std::printf("; %d; worst before %.1f\n", c.rounds, 1000 * worst_before);
      ++bodies, rounds += c.rounds, within += worst <= 0.01, within_before += worst_before <= 0.01;
    }
  }
  std::printf("synthesis: %d requests inside the 5-95 %% range (%d outside it skipped), %d bodies: %.1f %% within 1 cm on every feature "
              "(%.1f %% before the measure-again loop), %.1f rounds a body\n",
              requests, skipped, bodies, 100.0 * within / std::max(1, bodies), 100.0 * within_before / std::max(1, bodies),
              static_cast<double>(rounds) / std::max(1, bodies));
  std::printf("synthesis: error per feature, mean / worst (mm):");
  for (std::size_t j = 0; j < names.size(); ++j)
    std::printf(" %s %.2f / %.2f", names[j].c_str(), 1000 * sum_per_feature[j] / std::max(1, bodies), 1000 * worst_per_feature[j]);
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  int cases = 16, posed = 8;
  bool repeat = true;
  const char* csv = nullptr;
  const char* schedule = nullptr;
  int synthesis = 0;
  std::uint64_t seeds = 7000;  // near-rest people from here, posed from here + 1000
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--cases") == 0 && a + 1 < argc) cases = std::atoi(argv[++a]);
    else if (std::strcmp(argv[a], "--posed") == 0 && a + 1 < argc) posed = std::atoi(argv[++a]);
    else if (std::strcmp(argv[a], "--no-repeat") == 0) repeat = false;
    else if (std::strcmp(argv[a], "--seeds") == 0 && a + 1 < argc) seeds = std::strtoull(argv[++a], nullptr, 10);
    else if (std::strcmp(argv[a], "--csv") == 0 && a + 1 < argc) csv = argv[++a];
    else if (std::strcmp(argv[a], "--cache") == 0 && a + 1 < argc) cache_dir = argv[++a];
    else if (std::strcmp(argv[a], "--schedule") == 0 && a + 1 < argc) schedule = argv[++a];
    else if (std::strcmp(argv[a], "--synthesis") == 0 && a + 1 < argc) synthesis = std::atoi(argv[++a]);
    else {
      std::fprintf(stderr, "usage: bench_measure [--cases N (16)] [--posed N (8)] [--seeds S (7000)] [--no-repeat] [--csv FILE] [--cache DIR] [--schedule FILE] [--synthesis N (0)]\n");
      return 2;
    }
  }
  body::MakeHuman model(body::find_makehuman_data());
  const auto& t = model.body_template();
  const anthropometry::Measurer measurer = anthropometry::makehuman_measurer(t.mesh.triangles, t.landmarks);
  const fit::RegistrationTemplate tmpl{t.mesh.positions, t.mesh.triangles, t.landmarks, fit::default_poor_regions(model)};
  fit::FitOptions fit_options;
  if (schedule) fit_options.schedule = fit::Schedule::read(schedule);
  fit::Registration registration(tmpl, fit_options);
  const std::size_t k = measurer.definitions().size();
  FILE* out = csv ? std::fopen(csv, "w") : nullptr;
  if (out) {
    std::fprintf(out, "set,person,body");
    for (const auto& d : measurer.definitions()) std::fprintf(out, ",%s", d.name.c_str());
    std::fprintf(out, "\n");
  }
  auto row = [&](const char* set, const std::string& id, const char* which, const std::vector<double>& v) {
    if (!out) return;
    std::fprintf(out, "%s,%s,%s", set, id.c_str(), which);
    for (double x : v) std::fprintf(out, ",%.6f", x);
    std::fprintf(out, "\n");
  };
  double measure_seconds = 0;
  int measured = 0;
  auto timed = [&](const mesh::Points& p) {
    const auto t0 = std::chrono::steady_clock::now();
    auto v = measurer.measure_all(p);
    measure_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++measured;
    return v;
  };
  // measure --standard-posture's way with a posed fit (app/standard_posture.h): its pose
  // estimated as the import estimates it, then unposed to the template's stance; the truth it is
  // judged against is the same person standing in the rest pose.
  const store::TemplateRecord record = app::makehuman_template_record(model);
  const match::PoseEstimator poses(*record.rig, record.rest_positions, record.triangles);
  auto run = [&](const char* set, int count, std::uint64_t seed0, double pose_deg, bool twice) {
    std::vector<Column> accuracy(k), repeatability(k), standard(k), as_posed_vs_rest(k), truth_unposed(k);
    std::vector<double> mean_truth(k, 0);
    for (int i = 0; i < count; ++i) {
      body::PopulationOptions po;
      po.seed = seed0 + static_cast<std::uint64_t>(i);
      po.sex = i % 2 ? body::SexChoice::male : body::SexChoice::female;
      po.pose_deg = pose_deg;
      body::Person person = body::draw_person(po, 0);
      const mesh::Points truth = body::realise_person(model, person);
      const auto tv = timed(truth);
      const mesh::Points fit = fit_scan(model, registration, truth, seed0 + 100 + static_cast<std::uint64_t>(i));
      const auto fv = timed(fit);
      add(accuracy, fv, tv);
      {
        body::Person at_rest = person;
        at_rest.pose.clear();
        const auto rv = measurer.measure_all(body::realise_person(model, at_rest));
        std::string posture;
        const mesh::Points standing = app::in_standard_posture(*record.rig, fit, poses.estimate(fit), record.rest_positions, posture);
        add(standard, measurer.measure_all(standing), rv);
        add(as_posed_vs_rest, fv, rv);
        // The unposing's own share: the posed truth unposed the same way.
        std::string truth_posture;
        add(truth_unposed, measurer.measure_all(app::in_standard_posture(*record.rig, truth, poses.estimate(truth), record.rest_positions, truth_posture)), rv);
      }
      for (std::size_t j = 0; j < k; ++j) mean_truth[j] += tv[j] / count;
      row(set, person.id, "truth", tv);
      row(set, person.id, "fit", fv);
      if (twice) {
        const auto gv = timed(fit_scan(model, registration, truth, seed0 + 200 + static_cast<std::uint64_t>(i)));
        add(repeatability, gv, fv);
        row(set, person.id, "refit", gv);
      }
      std::fprintf(stderr, "%s %d/%d %s\n", set, i + 1, count, person.id.c_str());
    }
    char title[200];
    std::snprintf(title, sizeof title, "%s: fit against truth, %d bodies (poses up to %.0f deg), mm", set, count, pose_deg);
    report(title, measurer, accuracy, mean_truth);
    std::snprintf(title, sizeof title, "%s: the fit as posed against the truth standing at rest, mm", set);
    report(title, measurer, as_posed_vs_rest, mean_truth);
    std::snprintf(title, sizeof title, "%s: the fit unposed to the template's stance (measure --standard-posture) against the truth at rest, mm", set);
    report(title, measurer, standard, mean_truth);
    std::snprintf(title, sizeof title, "%s: the truth as posed, in the standard posture the same way, against it at rest (the unposing's own error), mm", set);
    report(title, measurer, truth_unposed, mean_truth);
    if (twice) {
      std::snprintf(title, sizeof title, "%s: the same body scanned twice (scanner seeds differ), fit against fit, mm", set);
      report(title, measurer, repeatability, mean_truth);
    }
  };
  if (cases > 0) run("near-rest", cases, seeds, 5, repeat);
  if (posed > 0) run("posed", posed, seeds + 1000, 15, false);
  if (synthesis > 0) run_synthesis(model, registration, measurer, synthesis);
  if (measured > 0) std::printf("\nmeasuring: %.1f ms a body (all %zu measurements, one core)\n", 1000 * measure_seconds / measured, k);
  if (out) std::fclose(out);
  return 0;
}
