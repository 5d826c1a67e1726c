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
// usage: bench_measure [--cases N (16)] [--posed N (8)] [--no-repeat] [--csv FILE] [--cache DIR] [--schedule FILE]
// (--cache keeps the fits in DIR and reuses them: for trying changes to the definitions)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "anthropometry/measurer.h"
#include "body/data_dir.h"
#include "body/population.h"
#include "fit/poor_regions.h"
#include "fit/registration.h"
#include "mesh/mesh_file.h"
#include "mesh/ply_io.h"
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

void report(const char* title, const anthropometry::Measurer& m, const std::vector<Column>& cols, const std::vector<double>& mean_truth) {
  std::printf("\n%s\n%-18s %8s %8s %8s %8s %6s %9s\n", title, "measurement", "mean|d|", "bias", "p90|d|", "max|d|", "n", "truth");
  for (std::size_t i = 0; i < cols.size(); ++i) {
    std::vector<double> a;
    double bias = 0;
    for (double d : cols[i].diffs) a.push_back(std::abs(d)), bias += d;
    std::sort(a.begin(), a.end());
    double mean = 0;
    for (double d : a) mean += d;
    const double n = static_cast<double>(a.size());
    std::printf("%-18s %8.2f %8.2f %8.2f %8.2f %6zu %9.1f\n", m.definitions()[i].name.c_str(), n ? mean / n : NAN, n ? bias / n : NAN,
                n ? a[static_cast<std::size_t>(0.9 * (n - 1))] : NAN, n ? a.back() : NAN, a.size(), 1000 * mean_truth[i]);
  }
}

}  // namespace

int main(int argc, char** argv) {
  int cases = 16, posed = 8;
  bool repeat = true;
  const char* csv = nullptr;
  const char* schedule = nullptr;
  for (int a = 1; a < argc; ++a) {
    if (std::strcmp(argv[a], "--cases") == 0 && a + 1 < argc) cases = std::atoi(argv[++a]);
    else if (std::strcmp(argv[a], "--posed") == 0 && a + 1 < argc) posed = std::atoi(argv[++a]);
    else if (std::strcmp(argv[a], "--no-repeat") == 0) repeat = false;
    else if (std::strcmp(argv[a], "--csv") == 0 && a + 1 < argc) csv = argv[++a];
    else if (std::strcmp(argv[a], "--cache") == 0 && a + 1 < argc) cache_dir = argv[++a];
    else if (std::strcmp(argv[a], "--schedule") == 0 && a + 1 < argc) schedule = argv[++a];
    else {
      std::fprintf(stderr, "usage: bench_measure [--cases N (16)] [--posed N (8)] [--no-repeat] [--csv FILE] [--cache DIR] [--schedule FILE]\n");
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
  auto run = [&](const char* set, int count, std::uint64_t seed0, double pose_deg, bool twice) {
    std::vector<Column> accuracy(k), repeatability(k);
    std::vector<double> mean_truth(k, 0);
    for (int i = 0; i < count; ++i) {
      body::PopulationOptions po;
      po.seed = seed0 + static_cast<std::uint64_t>(i);
      po.sex = i % 2 ? body::SexChoice::male : body::SexChoice::female;
      po.pose_deg = pose_deg;
      body::Person person = body::draw_person(po, 0);
      const mesh::Points truth = body::realise_person(model, person);
      const auto tv = timed(truth);
      const auto fv = timed(fit_scan(model, registration, truth, seed0 + 100 + static_cast<std::uint64_t>(i)));
      add(accuracy, fv, tv);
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
    if (twice) {
      std::snprintf(title, sizeof title, "%s: the same body scanned twice (scanner seeds differ), fit against fit, mm", set);
      report(title, measurer, repeatability, mean_truth);
    }
  };
  if (cases > 0) run("near-rest", cases, 7000, 5, repeat);
  if (posed > 0) run("posed", posed, 8000, 15, false);
  std::printf("\nmeasuring: %.1f ms a body (all %zu measurements, one core)\n", 1000 * measure_seconds / std::max(1, measured), k);
  if (out) std::fclose(out);
  return 0;
}
