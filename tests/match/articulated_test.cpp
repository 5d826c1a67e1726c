// The articulated body model: its analytic Jacobian against central differences, its
// skinning against the full skeleton's, the rig's storage form (store/rig_codec.h), and the solver recovering a
// known pose and shape from markers.
#include <catch2/catch.hpp>

#include "body/landmarks.h"
#include "common/errors.h"
#include "common/random.h"
#include "helpers.h"
#include "match/articulated_body.h"
#include "match/body_rig.h"
#include "match/body_pose.h"
#include "match/body_solver.h"
#include "store/rig_codec.h"
#include "body/population.h"
#include "transfer/joint_regressor.h"

using namespace bodyspace;

namespace {
// A small shape space over the template: the mean is the template at rest, and the
// components are smooth fields (taller, wider, deeper, a longer torso), so that the joints
// move with the shape as they do in a real model.
struct TestSpace {
  Eigen::VectorXd mean, variances;
  Eigen::MatrixXd components;
  match::ShapeSpace view() const { return {&mean, &components, &variances}; }
};
TestSpace test_space(const mesh::Points& rest) {
  TestSpace s;
  const auto n = rest.rows();
  s.mean.resize(3 * n);
  for (Eigen::Index v = 0; v < n; ++v) s.mean.segment<3>(3 * v) = rest.row(v).transpose();
  s.components = Eigen::MatrixXd::Zero(3 * n, 4);
  const double floor = rest.col(1).minCoeff();
  for (Eigen::Index v = 0; v < n; ++v) {
    const Eigen::Vector3d x = rest.row(v).transpose();
    s.components(3 * v + 1, 0) = (x.y() - floor) * 0.1;
    s.components(3 * v + 0, 1) = x.x() * 0.1;
    s.components(3 * v + 2, 2) = x.z() * 0.1;
    s.components(3 * v + 1, 3) = std::max(0.0, x.y() - 0.9) * 0.1;
  }
  s.variances = Eigen::Vector4d(1, 1, 1, 1);
  return s;
}

const body::BodyRig& rig() {
  static const body::BodyRig r = [] {
    body::BodyRig out = match::make_rig(test::makehuman().skeleton(), test::makehuman().skin_weights(), transfer::default_joint_regressor(),
                                         static_cast<int>(test::makehuman().body_template().mesh.positions.rows()));
    body::set_shape_basis(out, body::shape_directions(test::makehuman()));
    return out;
  }();
  return r;
}

match::BodyParameters random_parameters(const match::ArticulatedBody& body, Random& rng, double pose_rad) {
  match::BodyParameters p = body.rest_parameters();
  for (int i = 0; i < 3; ++i) p.x(i) = rng.uniform(-0.3, 0.3);
  for (int i = 3; i < 6; ++i) p.x(i) = rng.uniform(-0.2, 0.2);
  for (int i = match::ParameterLayout::kPose; i < body.layout().shape(); ++i) p.x(i) = rng.uniform(-pose_rad, pose_rad);
  for (int i = body.layout().shape(); i < body.layout().size(); ++i) p.x(i) = rng.uniform(-1, 1);
  return p;
}
}  // namespace

TEST_CASE("articulated body: the analytic Jacobian agrees with central differences", "[match]") {
  const TestSpace space = test_space(test::makehuman().body_template().mesh.positions);
  const match::ArticulatedBody body(space.view(), rig());
  Random rng(7);
  const match::BodyParameters p = random_parameters(body, rng, 0.4);
  match::ArticulatedBody::State s;
  body.set(p, s);
  const int P = body.layout().size();
  Eigen::Matrix<double, 3, Eigen::Dynamic> J(3, P);
  double worst = 0;
  for (int v : {0, 1200, 4000, 6500, 9000, 11000, 13000}) {
    body.vertex(s, v, J);
    for (int c = 0; c < P; ++c) {
      const double h = 1e-6;
      match::BodyParameters a = p, b = p;
      a.x(c) += h;
      b.x(c) -= h;
      match::ArticulatedBody::State sa, sb;
      body.set(a, sa);
      body.set(b, sb);
      const Eigen::Vector3d numeric = (body.vertex(sa, v) - body.vertex(sb, v)) / (2 * h);
      worst = std::max(worst, (numeric - J.col(c)).norm());
    }
  }
  CHECK(worst < 1e-6);
}

TEST_CASE("articulated body: skinning on the major joints equals the full skeleton's", "[match]") {
  body::MakeHuman& mh = test::makehuman();
  const mesh::Points& rest = mh.body_template().mesh.positions;
  const TestSpace space = test_space(rest);
  const match::ArticulatedBody body(space.view(), rig());
  match::BodyParameters p = body.rest_parameters();
  match::ArticulatedBody::State s;
  body.set(p, s);
  CHECK((body.positions(s) - rest).cwiseAbs().maxCoeff() < 1e-12);  // rest pose, mean shape: the template

  // The same rotations through body::skin with every bone of the skeleton (minor bones at
  // identity) and the regressor's joints.
  const body::Skeleton& sk = mh.skeleton();
  std::vector<Eigen::Matrix3d> rotations(sk.bones.size(), Eigen::Matrix3d::Identity());
  Random rng(3);
  for (int j = 1; j < rig().joint_count(); ++j) {
    const Eigen::Vector3d aa(rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3));
    p.x.segment<3>(body.layout().pose(j)) = aa;
    rotations[static_cast<size_t>(sk.bone_index(rig().joints[static_cast<size_t>(j)]))] = body::rotation_of(aa);
  }
  body.set(p, s);
  const auto joints = transfer::default_joint_regressor().apply(rest);
  body::BonePositions bones;
  bones.heads.resize(static_cast<Eigen::Index>(sk.bones.size()), 3);
  bones.tails.resize(static_cast<Eigen::Index>(sk.bones.size()), 3);
  for (size_t b = 0; b < sk.bones.size(); ++b) {
    bones.heads.row(static_cast<Eigen::Index>(b)) = joints.at(sk.bones[b].head_joint).transpose();
    bones.tails.row(static_cast<Eigen::Index>(b)) = joints.at(sk.bones[b].tail_joint).transpose();
  }
  const mesh::Points skinned = body::skin(sk, mh.skin_weights(), bones, rotations, rest);
  CHECK((body.positions(s) - skinned).cwiseAbs().maxCoeff() < 1e-9);
}

TEST_CASE("body rig: stored and read back unchanged, and a damaged blob names what is wrong", "[match]") {
  const std::string bytes = store::encode_rig(rig());
  const body::BodyRig back = store::decode_rig(bytes, "template 1's rig");
  CHECK(back.joints == rig().joints);
  CHECK(back.parent == rig().parent);
  CHECK(back.skin_weight == rig().skin_weight);
  CHECK(back.head_vertex == rig().head_vertex);
  CHECK(rig().joint_count() == static_cast<int>(body::major_joints().size()));
  CHECK_THROWS_WITH(store::decode_rig(bytes.substr(0, bytes.size() / 2), "template 1's rig"),
                    Catch::Contains("template 1's rig") && Catch::Contains("truncated"));
  // A damaged column count cannot wrap the size check (a two-vertex rig, its count set to 2^32 - 1).
  body::BodyRig tiny;
  tiny.joints = {"root"};
  tiny.parent = {-1};
  tiny.head_offsets = {0, 1};
  tiny.head_vertex = {0};
  tiny.head_weight = {1};
  tiny.skin_offsets = {0, 1, 2};
  tiny.skin_joint = {0, 0};
  tiny.skin_weight = {1, 1};
  std::string damaged = store::encode_rig(tiny);
  CHECK_NOTHROW(store::decode_rig(damaged, "tiny"));
  damaged.replace(damaged.size() - 4, 4, std::string(4, '\xff'));
  CHECK_THROWS_WITH(store::decode_rig(damaged, "tiny"), Catch::Contains("tiny: a shape basis of 4294967295 columns"));
  CHECK_THROWS_WITH(rig().require_joint("elbow.L"), Catch::Contains("unknown joint 'elbow.L'") && Catch::Contains("lowerarm01.L"));
}

TEST_CASE("body solver: markers recover a posed body's pose and shape, and wrong markers do not pull it away", "[match]") {
  body::MakeHuman& mh = test::makehuman();
  const TestSpace space = test_space(mh.body_template().mesh.positions);
  const match::ArticulatedBody body(space.view(), rig());
  Random rng(11);
  const match::BodyParameters truth = random_parameters(body, rng, 0.25);
  match::ArticulatedBody::State s;
  body.set(truth, s);
  const mesh::Points target = body.positions(s);
  match::TermGroup markers;
  markers.loss = match::Loss::cauchy;
  markers.loss_scale = 2;
  const auto& landmarks = mh.body_template().landmarks;
  for (size_t i = 0; i < landmarks.size(); ++i) {
    Eigen::Vector3d at = target.row(landmarks[i].vertex).transpose();
    if (i % 12 == 5) at += Eigen::Vector3d(0.15, -0.1, 0.05);  // a marker put on the wrong place
    markers.terms.push_back(match::marker_term(landmarks[i].vertex, at, 0.005));
  }
  match::BodyParameters p = body.rest_parameters();
  p.x.segment<3>(3) = truth.x.segment<3>(3);  // start where the body stands
  match::SolveOptions o;
  o.max_iterations = 60;
  match::solve_body(body, p, {markers}, o);
  body.set(p, s);
  const double mean_error = (body.positions(s) - target).rowwise().norm().mean();
  INFO("mean vertex error " << mean_error * 1000 << " mm");
  CHECK(mean_error < 0.01);
}

TEST_CASE("body pose: unposing takes the stance out of a body, and reposing returns it", "[match]") {
  body::MakeHuman& mh = test::makehuman();
  const auto& tmpl = mh.body_template();
  body::PopulationOptions po;
  po.seed = 31;
  po.pose_deg = 15;
  double worst_round_trip = 0;
  std::vector<double> stance, left;
  for (int i = 0; i < 3; ++i) {
    body::Person person = body::draw_person(po, i);
    const mesh::Points posed = body::realise_person(mh, person);
    body::Person still = person;
    still.pose.clear();
    const mesh::Points rest_truth = body::realise_person(mh, still);
    body::BodyPose pose = match::estimate_pose(rig(), tmpl.mesh.positions, tmpl.mesh.triangles, posed);
    body::BodyPose rest_pose = match::estimate_pose(rig(), tmpl.mesh.positions, tmpl.mesh.triangles, rest_truth);
    const mesh::Points unposed = match::unpose(rig(), posed, pose, tmpl.mesh.positions);
    const mesh::Points unposed_rest = match::unpose(rig(), rest_truth, rest_pose, tmpl.mesh.positions);
    // A body at rest keeps its stature when unposed: its shape is not taken for a pose.
    auto stature = [](const mesh::Points& b) { return b.col(1).maxCoeff() - b.col(1).minCoeff(); };
    CHECK(std::abs(stature(unposed_rest) - stature(rest_truth)) < 0.005);
    CHECK(rest_pose.max_angle_deg() < 15);
    stance.push_back((posed - rest_truth).rowwise().norm().mean());
    left.push_back((unposed - unposed_rest).rowwise().norm().mean());
    worst_round_trip = std::max(worst_round_trip, (match::repose(rig(), unposed, pose) - posed).rowwise().norm().maxCoeff());
  }
  for (size_t i = 0; i < stance.size(); ++i) {
    INFO("body " << i << ": posed vs rest " << stance[i] * 1000 << " mm; unposed vs unposed rest " << left[i] * 1000 << " mm");
    CHECK(left[i] < 0.1 * stance[i]);
  }
  INFO("worst round trip " << worst_round_trip * 1000 << " mm");
  CHECK(worst_round_trip < 0.001);
}

TEST_CASE("body pose: bodies of another topology have no pose", "[match]") {
  const mesh::Points small = mesh::Points::Zero(10, 3);
  const auto& tmpl = test::makehuman().body_template();
  CHECK_THROWS_WITH(match::estimate_pose(rig(), tmpl.mesh.positions, tmpl.mesh.triangles, small),
                    Catch::Contains("10 vertices") && Catch::Contains("template topology"));
  // Nor do bodies of the template's topology without extent (every vertex at the origin).
  const match::PoseEstimator estimator(rig(), tmpl.mesh.positions, tmpl.mesh.triangles);
  const mesh::Points point = mesh::Points::Zero(tmpl.mesh.positions.rows(), 3);
  CHECK_THROWS_WITH(estimator.estimate(point), Catch::Contains("degenerate") && Catch::Contains("span 0.0"));
}
