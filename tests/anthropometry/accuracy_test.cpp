// Accuracy regression on fixed seeds: the measurements of bench_measure's first near-rest fits
// (seeds 7300, the people the definitions were not tried on; the same scanner and settings)
// against the same measurements of their true bodies, so that a change to the registration or
// the definitions that costs measurement accuracy fails here. docs/measurements.md's "fit vs
// truth" column averages 3.5 mm over 16 bodies. These two bodies give a mean |fit - truth| of
// 3.99 and 3.25 mm with gcc's Release build and 4.18 and 4.10 with clang's sanitizer build
// (the two compilers' fits differ in the last digits, and a measurement's level can fall on
// another side of a flat extreme), 34 of the 52 within issue 18's targets with both: the
// checks are on the two bodies together, a few tenths above the worse build.
#include <catch2/catch.hpp>

#include <cmath>

#include "anthropometry/measurer.h"
#include "fit/poor_regions.h"
#include "fit/registration_cache.h"
#include "helpers.h"

using namespace bodyspace;

TEST_CASE("accuracy: bench_measure's first two near-rest fits measure within their documented error of the truth", "[anthropometry][accuracy][data]") {
  auto& model = test::makehuman();
  const auto& t = model.body_template();
  const anthropometry::Measurer measurer = anthropometry::makehuman_measurer(t.mesh.triangles, t.landmarks);
  fit::RegistrationCache::Lease registration =
      fit::RegistrationCache::process().acquire({t.mesh.positions, t.mesh.triangles, t.landmarks, fit::default_poor_regions(model)}, {});
  double sum = 0;
  int within = 0, count = 0;
  for (int i = 0; i < 2; ++i) {
    // bench_measure's near-rest case i: a person of seed 7300 + i, scanned with seed 7400 + i.
    const test::ScannedPerson c =
        test::bench_scanned_person(7300 + static_cast<std::uint64_t>(i), i % 2 != 0, 7300 + 100 + static_cast<std::uint64_t>(i));
    const std::vector<double> fitted = measurer.measure_all(registration->fit(c.scan.mesh, c.scan.markers).positions);
    const std::vector<double> true_values = measurer.measure_all(c.truth);
    for (std::size_t k = 0; k < fitted.size(); ++k) {
      REQUIRE(std::isfinite(fitted[k]));
      const double d = 1000 * std::abs(fitted[k] - true_values[k]);
      sum += d;
      ++count;
      const bool girth = measurer.definitions()[k].name.find("girth") != std::string::npos;
      within += d <= (girth ? 5 : 3);
    }
  }
  const double mean = sum / static_cast<double>(count);
  INFO("two bodies: mean |fit - truth| " << mean << " mm over " << count << " measurements (3.62 gcc, 4.14 clang), " << within
                                         << " within target (34 both)");
  CHECK(mean < 4.4);
  CHECK(within >= 32);
}
