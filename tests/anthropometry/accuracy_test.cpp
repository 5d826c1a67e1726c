// Accuracy regression on fixed seeds: the measurements of bench_measure's first near-rest fits
// (seeds 7300, the people the definitions were not tried on; the same scanner and settings)
// against the same measurements of their true bodies, so that a change to the registration or
// the definitions that costs measurement accuracy fails here. The tolerance sits a few tenths
// of a millimetre above what these fits give (printed with the check), near the mean of
// docs/measurements.md's "fit vs truth" column (3.5 mm over 16 bodies).
#include <catch2/catch.hpp>

#include <cmath>

#include "anthropometry/measurer.h"
#include "body/population.h"
#include "fit/poor_regions.h"
#include "fit/registration_cache.h"
#include "helpers.h"
#include "scan/virtual_scanner.h"

using namespace bodyspace;

TEST_CASE("accuracy: bench_measure's first two near-rest fits measure within their documented error of the truth", "[anthropometry][accuracy][data]") {
  auto& model = test::makehuman();
  const auto& t = model.body_template();
  const anthropometry::Measurer measurer = anthropometry::makehuman_measurer(t.mesh.triangles, t.landmarks);
  fit::RegistrationCache::Lease registration =
      fit::RegistrationCache::process().acquire({t.mesh.positions, t.mesh.triangles, t.landmarks, fit::default_poor_regions(model)}, {});
  // What these two fits gave when the test was written: the mean |fit - truth| over the 26
  // measurements (mm), and how many measurements lay within issue 18's targets (girths 5 mm,
  // the rest 3 mm) on both bodies.
  const double expected_mean_mm[2] = {3.99, 3.25};
  const int expected_within[2] = {17, 17};
  for (int i = 0; i < 2; ++i) {
    body::PopulationOptions po;
    po.seed = 7300 + static_cast<std::uint64_t>(i);
    po.sex = i % 2 ? body::SexChoice::male : body::SexChoice::female;
    po.pose_deg = 5;
    body::Person person = body::draw_person(po, 0);
    const mesh::Points truth = body::realise_person(model, person);
    scan::ScanOptions so;
    so.set_seed(7300 + 100 + static_cast<std::uint64_t>(i));
    so.heads.noise_m = 0.001;
    so.markers.placement_noise_m = 0.005;
    const scan::Scan s = scan::scan_body(truth, t, scan::ScanTexture::checkerboard(), so);
    const std::vector<double> fitted = measurer.measure_all(registration->fit(s.mesh, s.markers).positions);
    const std::vector<double> true_values = measurer.measure_all(truth);
    double sum = 0;
    int within = 0;
    for (std::size_t k = 0; k < fitted.size(); ++k) {
      REQUIRE(std::isfinite(fitted[k]));
      const double d = 1000 * std::abs(fitted[k] - true_values[k]);
      sum += d;
      const bool girth = measurer.definitions()[k].name.find("girth") != std::string::npos;
      within += d <= (girth ? 5 : 3);
    }
    const double mean = sum / static_cast<double>(fitted.size());
    INFO("body " << i << ": mean |fit - truth| " << mean << " mm (expected " << expected_mean_mm[i] << "), " << within << " of "
                 << fitted.size() << " within target (expected " << expected_within[i] << ")");
    CHECK(mean < expected_mean_mm[i] + 0.3);
    CHECK(within >= expected_within[i] - 1);
  }
}
