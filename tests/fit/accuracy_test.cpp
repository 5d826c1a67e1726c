// Accuracy regression on fixed seeds: the registration's figures on bench_fit's first normal
// scans (the same people, scanner and settings), so that a change which costs accuracy fails
// here and not only in a benchmark nobody reran. The tolerances sit a few tenths of a
// millimetre above what these scans give (printed with each check), near the figures
// docs/registration.md and docs/performance.md state (bench_fit: median 6.16 mm over 8 normal
// scans, to scan 0.88 mm).
#include <catch2/catch.hpp>

#include "fit/poor_regions.h"
#include "fit/registration_cache.h"
#include "helpers.h"
#include "scan/score.h"
#include "spatial/triangle_bvh.h"

using namespace bodyspace;


TEST_CASE("accuracy: the registration fits bench_fit's first two normal scans to their documented error", "[fit][accuracy][data]") {
  auto& model = test::makehuman();
  const auto& t = model.body_template();
  fit::RegistrationCache::Lease registration =
      fit::RegistrationCache::process().acquire({t.mesh.positions, t.mesh.triangles, t.landmarks, fit::default_poor_regions(model)}, {});
  // What these two scans gave when the test was written (mm): mean vertex error, distance of
  // the seen vertices to the scan.
  const double expected_mean[2] = {6.80, 6.78}, expected_to_scan[2] = {0.92, 0.98};
  for (int i = 0; i < 2; ++i) {
    // bench_fit's normal case i: a person of seed 500 + i, scanned with seed i + 1.
    const test::ScannedPerson c = test::bench_scanned_person(500 + static_cast<std::uint64_t>(i), i % 2 != 0, static_cast<std::uint64_t>(i) + 1);
    const fit::FitSummary r = registration->fit(c.scan.mesh, c.scan.markers);
    const spatial::TriangleBvh scan_bvh(c.scan.mesh.positions, c.scan.mesh.triangles);
    const scan::FitScore score = scan::score_fit(r.positions, c.truth, c.scan.observed, scan_bvh);
    INFO("case " << i << ": mean " << score.all.mean_mm << " mm (expected " << expected_mean[i] << "), to scan " << score.to_scan.mean_mm
                 << " mm (expected " << expected_to_scan[i] << ")");
    CHECK(score.all.mean_mm < expected_mean[i] + 0.3);
    CHECK(score.to_scan.mean_mm < expected_to_scan[i] + 0.15);
    CHECK(r.termination != fit::Termination::cancelled);
  }
}
