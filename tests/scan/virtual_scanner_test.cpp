#include <catch2/catch.hpp>

#include "body/population.h"
#include "common/errors.h"
#include "helpers.h"
#include "mesh/geometry.h"
#include "mesh/ply_io.h"
#include "mesh/topology.h"
#include "scan/score.h"
#include "scan/virtual_scanner.h"

using namespace bodyspace;
using Catch::Matchers::Contains;

namespace {
// One adult and its scan, made once for the tests below (a scan takes seconds).
struct Scanned {
  mesh::Points body;
  scan::ScanOptions options;
  scan::Scan scan;
};
const Scanned& scanned() {
  static const Scanned s = [] {
    body::PopulationOptions po;
    po.seed = 21;
    po.sex = body::SexChoice::female;
    body::Person p = body::draw_person(po, 0);
    Scanned out;
    out.body = body::realise_person(test::makehuman(), p);
    out.options.set_seed(5);
    out.scan = scan::scan_body(out.body, test::makehuman().body_template(), scan::ScanTexture::checkerboard(), out.options);
    return out;
  }();
  return s;
}
}  // namespace

TEST_CASE("the scan surface lies within the range noise of the body", "[scan][data]") {
  const auto& s = scanned();
  const spatial::TriangleBvh truth(s.body, test::makehuman().body_template().mesh.triangles);
  std::vector<double> d;
  for (int v = 0; v < s.scan.mesh.vertex_count(); ++v) d.push_back(truth.closest_point(s.scan.mesh.positions.row(v).transpose()).distance);
  const auto stats = scan::error_stats(d);
  INFO("scan-to-body distance p95 " << stats.p95_mm << " mm, median " << stats.median_mm << " mm");
  CHECK(stats.p95_mm < 3.0 * s.options.heads.noise_m * 1000.0);
  CHECK(stats.median_mm < 1.0);
}

TEST_CASE("the scan is one oriented surface of CAESAR-like size", "[scan][data]") {
  const auto& m = scanned().scan.mesh;
  CHECK(m.triangle_count() > 150000);
  CHECK(m.triangle_count() < 400000);
  // Oriented: the enclosed volume (holes capped) is positive and close to the body's.
  const double v_scan = mesh::enclosed_volume(m.positions, m.triangles);
  const double v_body = mesh::enclosed_volume(scanned().body, test::makehuman().body_template().mesh.triangles);
  CHECK(v_scan == Approx(v_body).epsilon(0.05));
  // No edge is shared by more than two triangles (no duplicate layers).
  const auto edges = mesh::unique_edges(m.triangles);
  CHECK(edges.size() * 2 >= static_cast<size_t>(m.triangle_count()) * 3 - mesh::boundary_edges(m.triangles).size());
  CHECK(m.has_normals());
  CHECK(m.has_confidence());
  CHECK(m.has_colors());
}

TEST_CASE("holes are where a whole-body scanner leaves them", "[scan][data]") {
  std::map<std::string, double> missed;
  for (const auto& r : scanned().scan.stats.regions) {
    INFO(r.region << ": " << r.vertices << " vertices");
    CHECK(r.vertices > 5);
    missed[r.region] = r.unobserved;
  }
  CHECK(missed["soles"] > 0.8);
  CHECK(missed["top_of_head"] > 0.8);
  CHECK(missed["armpits"] > 0.1);
  CHECK(missed["inner_thighs"] > 0.05);
  // ... and the rest was seen: the front of the trunk, say.
  CHECK(scanned().scan.stats.observed_fraction > 0.6);
  CHECK(scanned().scan.stats.boundary_loops > 4);
}

TEST_CASE("confidence lies in [0,1] and is lower at grazing angles and on hole rims", "[scan][data]") {
  const auto& m = scanned().scan.mesh;
  CHECK(m.confidence.minCoeff() >= 0.0f);
  CHECK(m.confidence.maxCoeff() <= 1.0f);
  double grazing = 0, facing = 0;
  int ng = 0, nf = 0;
  for (int v = 0; v < m.vertex_count(); ++v) {
    const double ny = std::abs(m.normals(v, 1));
    if (ny > 0.85) grazing += m.confidence(v), ++ng;  // horizontal rays skim these
    if (ny < 0.15) facing += m.confidence(v), ++nf;
  }
  REQUIRE(ng > 100);
  REQUIRE(nf > 100);
  CHECK(grazing / ng < 0.5 * (facing / nf));
  const auto rim = mesh::boundary_vertices(m.triangles, m.vertex_count());
  for (int v = 0; v < m.vertex_count(); ++v)
    if (rim[static_cast<size_t>(v)]) CHECK(m.confidence(v) == 0.0f);
}

TEST_CASE("markers lie within the placement noise of the true landmarks, on the scan", "[scan][data]") {
  const auto& s = scanned();
  const auto& tmpl = test::makehuman().body_template();
  REQUIRE(s.scan.markers.size() == tmpl.landmarks.size());
  const spatial::TriangleBvh scan_bvh(s.scan.mesh.positions, s.scan.mesh.triangles);
  const double sigma = s.options.markers.placement_noise_m;
  std::vector<double> seen;  // landmarks the scan saw: the noise alone
  int unseen = 0;
  for (size_t i = 0; i < s.scan.markers.size(); ++i) {
    CHECK(s.scan.markers[i].name == tmpl.landmarks[i].name);
    const Eigen::Vector3d truth = s.body.row(tmpl.landmarks[i].vertex).transpose();
    const double d = (s.scan.markers[i].position - truth).norm();
    CHECK(scan_bvh.closest_point(s.scan.markers[i].position).distance < 1e-6);
    // A landmark in a hole of the scan (the crown, the crotch) gets its marker on the hole's
    // rim: as far from it as the rim is, give or take the noise.
    const double gap = scan_bvh.closest_point(truth).distance;
    if (gap < 0.002) {
      seen.push_back(d);
    } else {
      ++unseen;
      INFO(tmpl.landmarks[i].name << ": " << d * 1000 << " mm from a landmark " << gap * 1000 << " mm from the scan");
      CHECK(d < gap + 5 * sigma);
    }
  }
  const auto stats = scan::error_stats(seen);
  INFO("marker error over the " << seen.size() << " seen landmarks: mean " << stats.mean_mm << " mm, max " << stats.max_mm << " mm");
  CHECK(static_cast<double>(seen.size()) > 0.85 * static_cast<double>(s.scan.markers.size()));  // 4 heads miss the crown, the crotch and the armpits
  CHECK(stats.mean_mm < 2.0 * sigma * 1000);  // tangential 2-D noise has mean 1.25 sigma
  CHECK(stats.max_mm < 5.0 * sigma * 1000);
  CHECK(unseen > 0);  // the crown at least: else this test checks no rim
}

TEST_CASE("the same seed gives the same scan bytes, whatever the thread count", "[scan][data]") {
  const auto& tmpl = test::makehuman().body_template();
  scan::ScanOptions o;  // coarse, to keep the test quick
  o.heads.spacing_m = 0.006;
  o.fusion.voxel_m = 0.01;
  o.fusion.truncation_m = 0.03;
  o.fusion.behind_m = 0.02;
  o.set_seed(9);
  o.threads = 1;
  const auto a = scan::scan_body(tmpl.mesh.positions, tmpl, scan::ScanTexture::checkerboard(), o);
  o.threads = 2;
  const auto b = scan::scan_body(tmpl.mesh.positions, tmpl, scan::ScanTexture::checkerboard(), o);
  CHECK(mesh::serialize_ply(a.mesh) == mesh::serialize_ply(b.mesh));
  CHECK(scan::markers_to_csv(a.markers) == scan::markers_to_csv(b.markers));
  o.set_seed(10);
  const auto c = scan::scan_body(tmpl.mesh.positions, tmpl, scan::ScanTexture::checkerboard(), o);
  CHECK(mesh::serialize_ply(a.mesh) != mesh::serialize_ply(c.mesh));
}

TEST_CASE("dropped markers and the thigh bridge", "[scan][data]") {
  const auto& tmpl = test::makehuman().body_template();
  scan::ScanOptions o;
  o.heads.spacing_m = 0.004;
  o.fusion.voxel_m = 0.006;
  o.fusion.truncation_m = 0.018;
  o.fusion.behind_m = 0.012;
  o.markers.drop = 10;
  o.bridge = true;
  const auto s = scan::scan_body(tmpl.mesh.positions, tmpl, scan::ScanTexture::checkerboard(), o);
  CHECK(s.markers.size() == tmpl.landmarks.size() - 10);
  REQUIRE(s.stats.bridge_triangles >= 4);
  // The bridge joins the two thighs: its triangles span the gap between x < 0 and x > 0.
  const auto& m = s.mesh;
  for (Eigen::Index f = m.triangles.rows() - s.stats.bridge_triangles; f < m.triangles.rows(); ++f) {
    double lo = 1, hi = -1;
    for (int k = 0; k < 3; ++k) {
      lo = std::min(lo, m.positions(m.triangles(f, k), 0));
      hi = std::max(hi, m.positions(m.triangles(f, k), 0));
    }
    CHECK(lo < 0);
    CHECK(hi > 0);
  }
  o.markers.drop = 1000;
  CHECK_THROWS_WITH(scan::scan_body(tmpl.mesh.positions, tmpl, scan::ScanTexture::checkerboard(), o), Contains("--drop-markers"));
}

TEST_CASE("bad scanner input gets clear errors", "[scan][errors]") {
  const auto& tmpl = test::makehuman().body_template();
  const mesh::Mesh cube = test::unit_cube();
  CHECK_THROWS_WITH(scan::scan_body(cube.positions, tmpl, scan::ScanTexture::checkerboard(), {}),
                    Contains("8 vertices") && Contains("13380"));
  scan::ScanOptions o;
  o.heads.noise_m = 0.5;
  CHECK_THROWS_WITH(o.validate(), Contains("--noise-mm"));
  o = {};
  o.fusion.voxel_m = 0.0001;
  CHECK_THROWS_WITH(o.validate(), Contains("--voxel-mm"));
  o = {};
  o.markers.placement_noise_m = -1;
  CHECK_THROWS_WITH(o.validate(), Contains("--marker-noise-mm"));
  test::TempDir dir;
  test::write_text(dir / "tex.png", "garbage");
  CHECK_THROWS_WITH(scan::ScanTexture::from_png(dir / "tex.png"), Contains("tex.png"));
}
