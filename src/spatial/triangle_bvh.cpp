#include "spatial/triangle_bvh.h"

#include <embree3/rtcore.h>

#include <cfenv>
#include <cstring>

#include "common/errors.h"
#include "mesh/geometry.h"
#include "mesh/topology.h"

namespace bodyspace::spatial {
namespace {

RTCDevice shared_device() {
  // One device a process: Embree devices own thread pools and are costly to create.
  static RTCDevice device = [] {
    RTCDevice d = rtcNewDevice("verbose=0");
    if (!d) throw_internal("Embree: cannot create a device (error " + std::to_string(rtcGetDeviceError(nullptr)) + ")");
    return d;
  }();
  return device;
}

// Embree divides by zero on purpose (reciprocal ray directions, empty bounds); a caller
// that traps floating-point exceptions (the tests do) must not see those.
class FpTrapsOff {
 public:
  FpTrapsOff() : saved_(fegetexcept()) {
    if (saved_) fedisableexcept(saved_);
  }
  ~FpTrapsOff() {
    if (saved_) {
      feclearexcept(FE_ALL_EXCEPT);
      feenableexcept(saved_);
    }
  }

 private:
  int saved_;
};

}  // namespace

struct TriangleBvh::Impl {
  mesh::Points positions;
  mesh::Triangles triangles;
  std::vector<std::uint8_t> boundary_mask;  // per triangle: bit k set when edge (k, k+1) is a boundary edge
  RTCScene scene = nullptr;

  ~Impl() {
    FpTrapsOff traps_off;
    if (scene) rtcReleaseScene(scene);
  }

  struct QueryState {
    const Impl* self;
    Eigen::Vector3d p;
    ClosestPoint best;
  };

  static bool point_query(RTCPointQueryFunctionArguments* args) {
    auto* st = static_cast<QueryState*>(args->userPtr);
    const Impl& s = *st->self;
    const auto f = static_cast<Eigen::Index>(args->primID);
    const auto cp = mesh::closest_point_on_triangle(st->p, s.positions.row(s.triangles(f, 0)).transpose(),
                                                    s.positions.row(s.triangles(f, 1)).transpose(),
                                                    s.positions.row(s.triangles(f, 2)).transpose());
    const double d = (cp.point - st->p).norm();
    if (d >= st->best.distance) return false;
    st->best.distance = d;
    st->best.triangle = static_cast<int>(f);
    st->best.point = cp.point;
    st->best.barycentric = cp.barycentric;
    args->query->radius = static_cast<float>(d);
    return true;
  }
};

namespace {
// Embree's scene over the mesh (positions in single precision: the closest points are
// recomputed in double by point_query).
RTCScene build_scene(const mesh::Points& positions, const mesh::Triangles& triangles) {
  FpTrapsOff traps_off;
  RTCDevice device = shared_device();
  RTCScene scene = rtcNewScene(device);
  // Medium: a scan of 313k triangles builds in about a third of the time high took (0.25 s
  // against 0.6 s for a fit's two scan BVHs, 2 cores), with the same closest-point times.
  rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_MEDIUM);
  RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                        3 * sizeof(float), static_cast<size_t>(positions.rows())));
  for (Eigen::Index i = 0; i < positions.rows(); ++i)
    for (int k = 0; k < 3; ++k) v[3 * i + k] = static_cast<float>(positions(i, k));
  auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), static_cast<size_t>(triangles.rows())));
  for (Eigen::Index f = 0; f < triangles.rows(); ++f)
    for (int k = 0; k < 3; ++k) idx[3 * f + k] = static_cast<unsigned>(triangles(f, k));
  rtcCommitGeometry(geom);
  rtcAttachGeometry(scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(scene);
  if (rtcGetDeviceError(device) != RTC_ERROR_NONE) {
    rtcReleaseScene(scene);
    throw_internal("Embree: building the BVH failed");
  }
  return scene;
}
}  // namespace

TriangleBvh::TriangleBvh(const mesh::Points& positions, const mesh::Triangles& triangles)
    : impl_(std::make_unique<Impl>()) {
  impl_->positions = positions;
  impl_->triangles = triangles;
  impl_->scene = build_scene(positions, triangles);
  // Boundary edges, so that a closest point can say whether it lies on a hole's rim.
  impl_->boundary_mask = mesh::boundary_edge_mask(triangles, static_cast<int>(positions.rows()));
}

TriangleBvh::TriangleBvh(const mesh::Points& positions, const TriangleBvh& same_topology)
    : impl_(std::make_unique<Impl>()) {
  if (positions.rows() != same_topology.positions().rows())
    throw_internal("TriangleBvh: " + std::to_string(positions.rows()) + " positions for a mesh of " +
                   std::to_string(same_topology.positions().rows()) + " vertices");
  impl_->positions = positions;
  impl_->triangles = same_topology.impl_->triangles;
  impl_->boundary_mask = same_topology.impl_->boundary_mask;
  impl_->scene = build_scene(positions, impl_->triangles);
}

TriangleBvh::~TriangleBvh() = default;
TriangleBvh::TriangleBvh(TriangleBvh&&) noexcept = default;
TriangleBvh& TriangleBvh::operator=(TriangleBvh&&) noexcept = default;

const mesh::Points& TriangleBvh::positions() const { return impl_->positions; }
const mesh::Triangles& TriangleBvh::triangles() const { return impl_->triangles; }
const std::vector<std::uint8_t>& TriangleBvh::boundary_mask() const { return impl_->boundary_mask; }

RayHit TriangleBvh::intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_min,
                              double t_max) const {
  FpTrapsOff traps_off;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh;
  rh.ray.org_x = static_cast<float>(origin(0));
  rh.ray.org_y = static_cast<float>(origin(1));
  rh.ray.org_z = static_cast<float>(origin(2));
  rh.ray.dir_x = static_cast<float>(direction(0));
  rh.ray.dir_y = static_cast<float>(direction(1));
  rh.ray.dir_z = static_cast<float>(direction(2));
  rh.ray.tnear = static_cast<float>(t_min);
  rh.ray.tfar = std::isfinite(t_max) ? static_cast<float>(t_max) : std::numeric_limits<float>::infinity();
  rh.ray.mask = 0xffffffffu;
  rh.ray.flags = 0;
  rh.ray.time = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &ctx, &rh);
  RayHit out;
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return out;
  out.hit = true;
  out.triangle = static_cast<int>(rh.hit.primID);
  out.t = rh.ray.tfar;
  // Embree's (u, v) weigh corners 1 and 2; recompute the point in double from them.
  const double u = rh.hit.u, w = rh.hit.v;
  out.barycentric = Eigen::Vector3d(1.0 - u - w, u, w);
  const auto f = static_cast<Eigen::Index>(out.triangle);
  out.point = out.barycentric(0) * impl_->positions.row(impl_->triangles(f, 0)).transpose() +
              out.barycentric(1) * impl_->positions.row(impl_->triangles(f, 1)).transpose() +
              out.barycentric(2) * impl_->positions.row(impl_->triangles(f, 2)).transpose();
  return out;
}

bool TriangleBvh::occluded(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_min,
                           double t_max) const {
  FpTrapsOff traps_off;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRay ray;
  ray.org_x = static_cast<float>(origin(0));
  ray.org_y = static_cast<float>(origin(1));
  ray.org_z = static_cast<float>(origin(2));
  ray.dir_x = static_cast<float>(direction(0));
  ray.dir_y = static_cast<float>(direction(1));
  ray.dir_z = static_cast<float>(direction(2));
  ray.tnear = static_cast<float>(t_min);
  ray.tfar = std::isfinite(t_max) ? static_cast<float>(t_max) : std::numeric_limits<float>::infinity();
  ray.mask = 0xffffffffu;
  ray.flags = 0;
  ray.time = 0;
  rtcOccluded1(impl_->scene, &ctx, &ray);
  return ray.tfar < 0;  // Embree sets tfar to -inf when occluded
}

ClosestPoint TriangleBvh::closest_point(const Eigen::Vector3d& p, double max_distance) const {
  FpTrapsOff traps_off;
  RTCPointQuery q;
  q.x = static_cast<float>(p(0));
  q.y = static_cast<float>(p(1));
  q.z = static_cast<float>(p(2));
  q.time = 0;
  q.radius = std::isfinite(max_distance) ? static_cast<float>(max_distance) : std::numeric_limits<float>::infinity();
  RTCPointQueryContext ctx;
  rtcInitPointQueryContext(&ctx);
  Impl::QueryState st{impl_.get(), p, {}};
  if (std::isfinite(max_distance)) st.best.distance = max_distance;
  rtcPointQuery(impl_->scene, &q, &ctx, &Impl::point_query, &st);
  ClosestPoint& best = st.best;
  if (!best.found()) {
    best.distance = std::numeric_limits<double>::infinity();
    return best;
  }
  // On a boundary when the point is on an edge (one weight zero) that is a boundary edge,
  // or at a corner (two weights zero) that touches one.
  const std::uint8_t mask = impl_->boundary_mask[static_cast<size_t>(best.triangle)];
  if (mask) {
    const Eigen::Vector3d& b = best.barycentric;
    constexpr double eps = 1e-9;
    for (int k = 0; k < 3 && !best.on_boundary; ++k) {
      // Edge (k, k+1) is opposite corner k+2.
      const int opposite = (k + 2) % 3;
      if ((mask >> k & 1u) && b(opposite) <= eps) best.on_boundary = true;
    }
  }
  return best;
}

}  // namespace bodyspace::spatial
