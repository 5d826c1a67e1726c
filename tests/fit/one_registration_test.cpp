// The pieces every fit shares (issue "One registration"): one point term, one compatibility
// rule, one poor-region weighting, one marker resolver, one cancellation rule, a scan target
// built once and handed down, and registrations prepared once per template.
#include <catch2/catch.hpp>

#include <thread>

#include "common/errors.h"
#include "fit/correspondence.h"
#include "fit/point_term.h"
#include "fit/poor_regions.h"
#include "fit/registration_cache.h"
#include "helpers.h"
#include "scan/markers.h"

using namespace bodyspace;
using Catch::Matchers::Contains;

namespace {
struct SphereTemplate : test::SphereTemplate {
  fit::RegistrationTemplate registration_template() const { return {tmpl.positions, tmpl.triangles, landmarks, {}, "the sphere"}; }
};
fit::FitOptions sphere_options() {
  fit::FitOptions o;
  o.schedule.low_resolution_vertices = 162;
  return o;
}
mesh::Mesh stretched_sphere(const mesh::Mesh& m) {
  mesh::Mesh out = m;
  out.positions = m.positions * Eigen::Vector3d(1.1, 0.95, 1.05).asDiagonal();
  out.positions.col(1).array() += 0.9;
  return out;
}
}  // namespace

TEST_CASE("one point term: a surface term's cost is its distance across the surface, a tenth along it, over sigma", "[fit][one]") {
  const int v = 0;
  const double c = 1;
  const fit::PointTerm t = fit::surface_term(&v, &c, 1, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitY(), 0.01, 0.1);
  const Eigen::Matrix3d A = t.metric();
  // 1 cm across the surface costs 1 (one sigma); 1 cm along it a tenth of that, squared.
  CHECK((A * Eigen::Vector3d(0, 0.01, 0)).squaredNorm() == Approx(1.0));
  CHECK((A * Eigen::Vector3d(0.01, 0, 0)).squaredNorm() == Approx(0.01));
  CHECK_FALSE(t.isotropic());
  const fit::PointTerm m = fit::marker_term(3, Eigen::Vector3d(1, 2, 3), scan::kMarkerSigmaMetres);
  CHECK(m.isotropic());
  CHECK((m.metric() * Eigen::Vector3d(0.005, 0, 0)).squaredNorm() == Approx(1.0));  // 5 mm off is one sigma
  CHECK(m.target.isApprox(Eigen::RowVector3d(1, 2, 3)));
}

TEST_CASE("one compatibility rule: normals less than 90 degrees apart on the scan, 60 while searching", "[fit][one]") {
  const Eigen::Vector3d up = Eigen::Vector3d::UnitY();
  auto at = [](double deg) { return Eigen::Vector3d(std::sin(deg * M_PI / 180), std::cos(deg * M_PI / 180), 0); };
  CHECK(fit::compatible_normals(up, at(0)));
  CHECK(fit::compatible_normals(up, at(89)));
  CHECK_FALSE(fit::compatible_normals(up, at(91)));
  CHECK(fit::compatible_normals(up, at(59), fit::kSearchNormalsCos));
  CHECK_FALSE(fit::compatible_normals(up, at(61), fit::kSearchNormalsCos));
}

TEST_CASE("one poor-region weighting: the factor lifted to the floor each use states", "[fit][one]") {
  Eigen::VectorXd f(3);
  f << 0, 0.5, 1;
  CHECK(fit::poor_region_weights(f, fit::kPoorRegionFloorWithMarkers).isApprox(f));
  const Eigen::VectorXd search = fit::poor_region_weights(f, fit::kPoorRegionFloorSearch);
  CHECK(search(0) == Approx(0.3));
  CHECK(search(1) == Approx(0.65));
  CHECK(search(2) == Approx(1.0));
  CHECK(fit::poor_region_weights(f, fit::kPoorRegionFloorMarkerless).isApprox(Eigen::VectorXd::Ones(3)));
}

TEST_CASE("one marker resolver: every unknown name listed, in one message, for every fit", "[fit][one]") {
  const SphereTemplate s;
  const std::vector<scan::Marker> markers = {{"l2", {0, 1, 0}}, {"LAB0", {0, 0, 0}}, {"l5", {1, 0, 0}}, {"LAB9", {0, 0, 0}}};
  CHECK_THROWS_WITH(scan::resolve_markers(s.landmarks, markers, "the template 'sphere'"),
                    Contains("markers the template 'sphere' does not know: LAB0, LAB9"));
  const auto known = scan::resolve_markers(s.landmarks, {markers[0], markers[2]}, "x");
  REQUIRE(known.size() == 2);
  CHECK(known[0].vertex == 2);
  CHECK(known[1].vertex == 5);
  // The registration says it the same way, naming its template.
  fit::Registration r(s.registration_template(), sphere_options());
  try {
    r.fit(stretched_sphere(s.tmpl), markers);
    FAIL("no error");
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::input);
    CHECK_THAT(e.what(), Contains("markers the sphere does not know: LAB0, LAB9"));
  }
}

TEST_CASE("one scan target: a fit handed the scan's target equals one that builds its own", "[fit][one]") {
  const SphereTemplate s;
  const mesh::Mesh scan = stretched_sphere(s.tmpl);
  const std::vector<scan::Marker> markers = s.markers_on(scan.positions);
  fit::Registration r(s.registration_template(), sphere_options());
  const fit::FitSummary own = r.fit(scan, markers);
  const fit::ScanTarget target(scan);
  fit::FitRequest request;
  request.scan = &scan;
  request.target = &target;
  request.markers = &markers;
  const fit::FitSummary shared = r.fit(request);
  CHECK((own.positions - shared.positions).cwiseAbs().maxCoeff() < 1e-7);
  CHECK((own.positions - scan.positions).rowwise().norm().mean() < 5e-4);
  // A target of another scan is refused.
  const mesh::Mesh other = test::icosphere(2, 0.3);
  const fit::ScanTarget wrong(other);
  request.target = &wrong;
  CHECK_THROWS_WITH(r.fit(request), Contains("of another scan"));
  // A point cloud is refused by the target, with the one message every fit gives.
  mesh::Mesh cloud = scan;
  cloud.triangles.resize(0, 3);
  CHECK_THROWS_WITH(fit::ScanTarget{cloud}, Contains("the scan has no triangles (a point cloud cannot be fitted"));
}

TEST_CASE("a fit from a start body near the scan uses the template's preparation and lands on the scan", "[fit][one]") {
  const SphereTemplate s;
  const mesh::Mesh scan = stretched_sphere(s.tmpl);
  const std::vector<scan::Marker> markers = s.markers_on(scan.positions);
  fit::Registration r(s.registration_template(), sphere_options());
  // The start: the scan's shape, 4 mm off along x (a model body that is nearly right).
  const mesh::Points start = scan.positions.rowwise() + Eigen::RowVector3d(0.004, 0, 0);
  fit::FitRequest request;
  request.scan = &scan;
  request.markers = &markers;
  request.start = &start;
  const fit::FitSummary from_start = r.fit(request);
  CHECK((from_start.positions - scan.positions).rowwise().norm().mean() < 5e-4);
  const mesh::Points wrong_size = test::icosphere(2, 0.3).positions;
  request.start = &wrong_size;
  CHECK_THROWS_WITH(r.fit(request), Contains("the start body has"));
}

TEST_CASE("one cancellation rule: a cancelled fit says cancelled, and a caller that needs a whole fit throws", "[fit][one]") {
  const SphereTemplate s;
  const mesh::Mesh scan = stretched_sphere(s.tmpl);
  fit::Registration r(s.registration_template(), sphere_options());
  fit::FitControl control;
  control.cancelled = [] { return true; };
  const fit::FitSummary cut = r.fit(scan, s.markers_on(scan.positions), control);
  CHECK(cut.termination == fit::Termination::cancelled);
  CHECK(cut.positions.rows() == s.tmpl.vertex_count());  // where it had got to
  CHECK_THROWS_WITH(fit::throw_if_cancelled(cut.termination), Contains("the fit was cancelled"));
  CHECK_NOTHROW(fit::throw_if_cancelled(fit::Termination::converged));
}

TEST_CASE("registrations are prepared once per template and options, and never shared by two fits at once", "[fit][one]") {
  const SphereTemplate s;
  fit::RegistrationCache cache;
  const fit::Registration* first = nullptr;
  {
    const fit::RegistrationCache::Lease a = cache.acquire(s.registration_template(), sphere_options());
    CHECK_FALSE(a.was_prepared());
    first = &*a;
    // While `a` is held, a second fit of the same template gets a registration of its own.
    const fit::RegistrationCache::Lease b = cache.acquire(s.registration_template(), sphere_options());
    CHECK(&*b != first);
  }
  CHECK(cache.built() == 2);
  const fit::RegistrationCache::Lease again = cache.acquire(s.registration_template(), sphere_options());
  CHECK(again.was_prepared());
  CHECK(cache.reused() == 1);
  // Other options, or another template's content, never reuse it.
  fit::FitOptions other = sphere_options();
  other.fold_radius_m = 0.004;
  CHECK_FALSE(cache.acquire(s.registration_template(), other).was_prepared());
  fit::RegistrationTemplate moved = s.registration_template();
  moved.positions(7, 0) += 1e-6;
  CHECK(fit::registration_key(moved, sphere_options()) != fit::registration_key(s.registration_template(), sphere_options()));
  CHECK_FALSE(cache.acquire(moved, sphere_options()).was_prepared());
  // Fits on leases from two threads at once agree with each other.
  const mesh::Mesh scan = stretched_sphere(s.tmpl);
  const std::vector<scan::Marker> markers = s.markers_on(scan.positions);
  mesh::Points out[2];
  std::thread t0([&] { out[0] = cache.acquire(s.registration_template(), sphere_options())->fit(scan, markers).positions; });
  std::thread t1([&] { out[1] = cache.acquire(s.registration_template(), sphere_options())->fit(scan, markers).positions; });
  t0.join();
  t1.join();
  CHECK((out[0] - out[1]).cwiseAbs().maxCoeff() < 1e-9);
}
