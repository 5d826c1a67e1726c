#include <catch2/catch.hpp>

#include "common/errors.h"
#include "helpers.h"
#include "scan/markers.h"
#include "scan/score.h"

using namespace bodyspace;
using Catch::Matchers::Contains;

TEST_CASE("error statistics in millimetres", "[scan][score]") {
  const auto s = scan::error_stats({0.001, 0.002, 0.003, 0.004, 0.010});
  CHECK(s.count == 5);
  CHECK(s.mean_mm == Approx(4.0));
  CHECK(s.median_mm == Approx(3.0));
  CHECK(s.max_mm == Approx(10.0));
  CHECK(s.p95_mm == Approx(8.8));
  CHECK(scan::error_stats({}).count == 0);
}

TEST_CASE("a fit is scored against its truth, split by what the scan saw", "[scan][score]") {
  const mesh::Mesh s = test::icosphere(2);
  const spatial::TriangleBvh scan(s.positions, s.triangles);
  mesh::Points fitted = s.positions;
  std::vector<bool> observed(static_cast<size_t>(s.vertex_count()), true);
  for (int v = 0; v < 10; ++v) {
    observed[static_cast<size_t>(v)] = false;
    fitted.row(v) *= 1.01;  // 1 cm out, in the "holes"
  }
  const auto score = scan::score_fit(fitted, s.positions, observed, scan);
  CHECK(score.all.count == s.vertex_count());
  CHECK(score.holes.count == 10);
  CHECK(score.seen.count == s.vertex_count() - 10);
  CHECK(score.holes.mean_mm == Approx(10.0));
  CHECK(score.seen.max_mm == Approx(0.0).margin(1e-9));
  CHECK(score.to_scan.max_mm < 1e-6);
  CHECK_THROWS_AS(scan::score_fit(fitted.topRows(5), s.positions, observed, scan), Error);
}

TEST_CASE("marker files round-trip and bad lines name the line", "[scan][markers]") {
  const std::vector<scan::Marker> m = {{"sellion", {0.1, 0.2, 0.3}}, {"crotch", {-0.5, 0, 1e-3}}};
  const auto back = scan::parse_markers(scan::markers_to_csv(m), "m.csv");
  REQUIRE(back.size() == 2);
  CHECK(back[1].name == "crotch");
  CHECK((back[0].position - m[0].position).norm() < 1e-9);
  CHECK_THROWS_WITH(scan::parse_markers("name,x,y,z\na,1,2\n", "m.csv"), Contains("m.csv:2") && Contains("4 fields"));
  CHECK_THROWS_WITH(scan::parse_markers("name,x,y,z\na,1,2,nan\n", "m.csv"), Contains("m.csv:2") && Contains("'nan'"));
  CHECK_THROWS_WITH(scan::parse_markers("name,x,y,z\na,1,2,3\na,1,2,3\n", "m.csv"), Contains("m.csv:3") && Contains("duplicate"));
  // A header alone is no markerless fit in disguise: every caller was given the file to fit with.
  CHECK_THROWS_WITH(scan::parse_markers("name,x,y,z\n", "m.csv"), Contains("m.csv: no markers"));
  CHECK_THROWS_WITH(scan::parse_markers("", "m.csv"), Contains("m.csv: no markers"));
}
