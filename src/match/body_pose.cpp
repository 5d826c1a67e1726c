#include "match/body_pose.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include "common/errors.h"
#include "match/body_solver.h"
#include "match/sampling.h"

namespace bodyspace::match {

namespace {
constexpr int kPoseSamples = 700;
constexpr int kFixedPointRounds = 8;

// Each joint's motion G_b = G_parent * T(h_b) R_b T(-h_b) for these joint centres.
std::vector<Eigen::Affine3d> joint_motions(const body::BodyRig& rig, const mesh::Points& heads, const std::vector<Eigen::Vector3d>& joints) {
  std::vector<Eigen::Affine3d> g(static_cast<size_t>(rig.joint_count()), Eigen::Affine3d::Identity());
  for (int b = 1; b < rig.joint_count(); ++b) {
    const Eigen::Vector3d h = heads.row(b).transpose();
    Eigen::Affine3d local = Eigen::Affine3d::Identity();
    local.translate(h);
    local.rotate(body::rotation_of(joints[static_cast<size_t>(b)]));
    local.translate(-h);
    g[static_cast<size_t>(b)] = g[static_cast<size_t>(rig.parent[static_cast<size_t>(b)])] * local;
  }
  return g;
}

void check_topology(const body::BodyRig& rig, const mesh::Points& body, const char* what) {
  if (body.rows() != rig.vertex_count())
    throw_usage(std::string(what) + " has " + std::to_string(body.rows()) + " vertices; the template has " +
                std::to_string(rig.vertex_count()) + " (only bodies in template topology have a pose)");
}
}  // namespace

// Each sample's offset from the posed reference, in metres over this, in the solver's cost.
constexpr double kPoseSampleSigmaM = 0.01;
// A body whose bounding box's diagonal is shorter than this has no pose to estimate.
constexpr double kPoseLeastExtentM = 0.01;

struct PoseEstimator::Impl {
  Impl(const body::BodyRig& r, const mesh::Points& ref, bool space) : rig(r), reference(ref), with_space(space) {}
  const body::BodyRig& rig;
  mesh::Points reference;
  bool with_space;
  Eigen::VectorXd own_mean;  ///< the reference as a shape space's mean (without a space)
  std::unique_ptr<ArticulatedBody> model;
  std::vector<int> samples;
  Eigen::Matrix3Xd start;  ///< the reference (or the space's mean) at the samples
  double pose_sigma_rad = 0.35;
};

PoseEstimator::PoseEstimator(const body::BodyRig& rig, const mesh::Points& reference, const mesh::Triangles& triangles,
                             const ShapeSpace* space)
    : impl_(std::make_unique<Impl>(rig, reference, space != nullptr)) {
  Impl& im = *impl_;
  check_topology(rig, reference, "the reference body");
  // Without a shape space, the reference with the rig's generic shape basis (and a global scale).
  if (!space) {
    im.own_mean.resize(3 * reference.rows());
    for (Eigen::Index v = 0; v < reference.rows(); ++v) im.own_mean.segment<3>(3 * v) = reference.row(v).transpose();
  }
  im.model = std::make_unique<ArticulatedBody>(space ? *space : ShapeSpace{&im.own_mean, &rig.shape_basis, &rig.shape_variances}, rig);
  im.samples = weighted_samples(vertex_areas(reference, triangles), kPoseSamples, 1);
  const mesh::Points mean = space ? im.model->rest_body(Eigen::VectorXd::Zero(im.model->layout().components)) : reference;
  im.start.resize(3, static_cast<Eigen::Index>(im.samples.size()));
  for (size_t i = 0; i < im.samples.size(); ++i) im.start.col(static_cast<Eigen::Index>(i)) = mean.row(im.samples[i]).transpose();
  // Without a shape space the reference's shape differs from the body's by centimetres, and a
  // weak prior lets the joints trade that for rotations no one stands in (the spine turned by
  // 90 degrees, measured); real stances stay within 20-30 degrees of rest.
  im.pose_sigma_rad = rig.shape_basis.cols() > 0 || space ? 0.35 : 0.15;
}
PoseEstimator::~PoseEstimator() = default;
PoseEstimator::PoseEstimator(PoseEstimator&&) noexcept = default;
PoseEstimator& PoseEstimator::operator=(PoseEstimator&&) noexcept = default;

body::BodyPose PoseEstimator::estimate(const mesh::Points& body) const {
  const Impl& im = *impl_;
  check_topology(im.rig, body, "the body");
  // A body without extent has no pose (the solver's answer was NaN, refused only by the
  // database's NOT NULL: found by a hostile probe).
  if (!body.allFinite()) throw_input("the body has coordinates that are not finite numbers: it has no pose");
  const double extent = (body.colwise().maxCoeff() - body.colwise().minCoeff()).norm();
  if (!(extent > kPoseLeastExtentM))
    throw_input("the body is degenerate: its vertices span " + std::to_string(extent) + " m, too little to have a pose");
  const auto count = static_cast<Eigen::Index>(im.samples.size());
  // The start: the similarity that best carries the reference's samples onto the body's.
  Eigen::Matrix3Xd seen(3, count);
  for (Eigen::Index i = 0; i < count; ++i) seen.col(i) = body.row(im.samples[static_cast<size_t>(i)]).transpose();
  const Eigen::Matrix4d sim = Eigen::umeyama(im.start, seen, true);
  const double s = sim.topLeftCorner<3, 3>().col(0).norm();
  BodyParameters p = im.model->rest_parameters();
  p.base_rotation = sim.topLeftCorner<3, 3>() / s;
  p.x.segment<3>(ParameterLayout::kTranslation) = sim.topRightCorner<3, 1>();
  if (!im.with_space) p.x(ParameterLayout::kScale) = std::log(s);
  TermGroup g;
  g.loss = Loss::cauchy;
  g.loss_scale = 2;
  for (int v : im.samples) g.terms.push_back(marker_term(v, body.row(v).transpose(), kPoseSampleSigmaM));
  // Pose, shape and placement in one solve. (A first solve of the shape and placement alone,
  // as before, reached the same minimum in 11 more iterations: bench_pose, "apart 0.00".)
  // Converged tightly: a stored pose, and the models built from it, must not depend on where
  // a looser stop happened to fall (two compilers' rounding then gave 4th-decimal differences
  // in a model's variance, measured).
  SolveOptions o;
  o.solve_scale = !im.with_space;
  o.pose_sigma_rad = im.pose_sigma_rad;
  o.max_iterations = 50;
  o.function_tolerance = 1e-13;
  o.parameter_tolerance = 1e-12;
  solve_body(*im.model, p, {g}, o);

  body::BodyPose out;
  out.rotation = body::rotation_of(p.x.segment<3>(ParameterLayout::kRotation)) * p.base_rotation;
  out.translation = p.translation();
  out.joints.assign(static_cast<size_t>(im.rig.joint_count()), Eigen::Vector3d::Zero());
  for (int j = 1; j < im.rig.joint_count(); ++j) out.joints[static_cast<size_t>(j)] = p.x.segment<3>(im.model->layout().pose(j));
  ArticulatedBody::State st;
  im.model->set(p, st);
  double ss = 0;
  for (int v : im.samples) ss += (im.model->vertex(st, v) - body.row(v).transpose()).squaredNorm();
  out.residual_m = std::sqrt(ss / static_cast<double>(std::max<Eigen::Index>(1, count)));
  unpose(im.rig, body, out, im.reference);  // the placement that reposes the unposed body onto this one
  bool finite = out.rotation.allFinite() && out.translation.allFinite() && std::isfinite(out.residual_m);
  for (const Eigen::Vector3d& j : out.joints) finite = finite && j.allFinite();
  if (!finite) throw_input("the body's pose could not be estimated (the solver found no finite pose: a degenerate body)");
  return out;
}

body::BodyPose estimate_pose(const body::BodyRig& rig, const mesh::Points& reference, const mesh::Triangles& triangles, const mesh::Points& body,
                             const ShapeSpace* space) {
  check_topology(rig, body, "the body");
  return PoseEstimator(rig, reference, triangles, space).estimate(body);
}

mesh::Points unpose(const body::BodyRig& rig, const mesh::Points& body, body::BodyPose& pose, const mesh::Points& reference) {
  check_topology(rig, body, "the body");
  if (pose.joints.size() != static_cast<size_t>(rig.joint_count())) throw_internal("unpose: a pose of another rig");
  // Into the body's own frame, then each vertex through the inverse of its blended motion; the
  // joints come from the unposed body itself, so the two are solved together (a fixed point
  // that small rotations reach in a few rounds).
  const mesh::Points y = (body.rowwise() - pose.translation.transpose()) * pose.rotation;
  mesh::Points rest = y;
  const int n = rig.vertex_count();
  // A body in the rest pose (a synthesized person) needs no skinning inverted: every joint's
  // motion is the identity.
  const bool at_rest = std::all_of(pose.joints.begin(), pose.joints.end(), [](const Eigen::Vector3d& a) { return a.isZero(0); });
  // The joint centres read only the regressor's vertices, so the rounds before the last move
  // only those (the same fixed point, a tenth of the work); the last moves every vertex.
  std::vector<int> heads(rig.head_vertex);
  std::sort(heads.begin(), heads.end());
  heads.erase(std::unique(heads.begin(), heads.end()), heads.end());
  for (int round = 0; round < (at_rest ? 0 : kFixedPointRounds); ++round) {
    const std::vector<Eigen::Affine3d> g = joint_motions(rig, body::joint_centres(rig, rest), pose.joints);
    const bool last = round + 1 == kFixedPointRounds;
    for (int k = 0; k < (last ? n : static_cast<int>(heads.size())); ++k) {
      const int v = last ? k : heads[static_cast<size_t>(k)];
      Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
      Eigen::Vector3d a = Eigen::Vector3d::Zero();
      for (int e = rig.skin_offsets[static_cast<size_t>(v)]; e < rig.skin_offsets[static_cast<size_t>(v) + 1]; ++e) {
        const auto& m = g[static_cast<size_t>(rig.skin_joint[static_cast<size_t>(e)])];
        const double w = rig.skin_weight[static_cast<size_t>(e)];
        A += w * m.linear();
        a += w * m.translation();
      }
      rest.row(v) = A.partialPivLu().solve(y.row(v).transpose() - a).transpose();
    }
  }
  // Placed as the reference stands: root joint over the reference's, soles on its floor.
  const Eigen::RowVector3d root = body::joint_centres(rig, rest).row(0), ref_root = body::joint_centres(rig, reference).row(0);
  const Eigen::Vector3d d(ref_root.x() - root.x(), reference.col(1).minCoeff() - rest.col(1).minCoeff(), ref_root.z() - root.z());
  rest.rowwise() += d.transpose();
  pose.translation -= pose.rotation * d;
  return rest;
}

mesh::Points repose(const body::BodyRig& rig, const mesh::Points& rest, const body::BodyPose& pose) {
  check_topology(rig, rest, "the body");
  if (pose.joints.size() != static_cast<size_t>(rig.joint_count())) throw_internal("repose: a pose of another rig");
  const std::vector<Eigen::Affine3d> g = joint_motions(rig, body::joint_centres(rig, rest), pose.joints);
  mesh::Points out(rest.rows(), 3);
  for (int v = 0; v < rig.vertex_count(); ++v) {
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    for (int e = rig.skin_offsets[static_cast<size_t>(v)]; e < rig.skin_offsets[static_cast<size_t>(v) + 1]; ++e)
      x += rig.skin_weight[static_cast<size_t>(e)] * (g[static_cast<size_t>(rig.skin_joint[static_cast<size_t>(e)])] * rest.row(v).transpose());
    out.row(v) = (pose.rotation * x + pose.translation).transpose();
  }
  return out;
}

}  // namespace bodyspace::match
