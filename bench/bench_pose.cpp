// Pose estimation of fitted bodies (match/body_pose.h): what every import of a fit, every
// unposed model and every model edit pays once per body. Generated adults (seeds 6100+, not
// a test's), each posed (joints up to --pose degrees) and at rest; for each: the estimate's
// time, the unposing's time, and how much of the stance unposing takes out (the unposed
// posed body against the unposed rest body of the same person, mean over vertices, against
// the posed body's own distance from its rest body). The same figures for the two-stage
// solve the estimator replaced (the shape and placement alone, then everything, on the same
// samples and objective), and how far the two estimates lie apart: they should reach the
// same minimum.
// usage: bench_pose [--bodies N (40)] [--pose DEG (15)] [--seed S (6100)]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "app/template_record.h"
#include "body/data_dir.h"
#include "body/population.h"
#include "match/body_pose.h"
#include "match/body_solver.h"
#include "match/sampling.h"

using namespace bodyspace;

namespace {
double ms_since(std::chrono::steady_clock::time_point t0) {
  return 1000 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}
// The two-stage estimate (what PoseEstimator did before it solved in one stage): the reference (with the rig's shape basis and a scale)
// posed onto the body's samples by Levenberg-Marquardt, a Cauchy loss and a prior on the joints.
body::BodyPose solver_pose(const body::BodyRig& rig, const mesh::Points& reference, const mesh::Triangles& triangles,
                           const mesh::Points& body) {
  Eigen::VectorXd mean(3 * reference.rows());
  for (Eigen::Index v = 0; v < reference.rows(); ++v) mean.segment<3>(3 * v) = reference.row(v).transpose();
  const match::ShapeSpace own{&mean, &rig.shape_basis, &rig.shape_variances};
  const match::ArticulatedBody model(own, rig);
  const std::vector<int> samples = match::weighted_samples(match::vertex_areas(reference, triangles), 700, 1);
  Eigen::Matrix3Xd from(3, static_cast<Eigen::Index>(samples.size())), to(3, static_cast<Eigen::Index>(samples.size()));
  for (size_t i = 0; i < samples.size(); ++i) {
    from.col(static_cast<Eigen::Index>(i)) = reference.row(samples[i]).transpose();
    to.col(static_cast<Eigen::Index>(i)) = body.row(samples[i]).transpose();
  }
  const Eigen::Matrix4d sim = Eigen::umeyama(from, to, true);
  const double s = sim.topLeftCorner<3, 3>().col(0).norm();
  match::BodyParameters p = model.rest_parameters();
  p.base_rotation = sim.topLeftCorner<3, 3>() / s;
  p.x.segment<3>(match::ParameterLayout::kTranslation) = sim.topRightCorner<3, 1>();
  p.x(match::ParameterLayout::kScale) = std::log(s);
  match::TermGroup g;
  g.loss = match::Loss::cauchy;
  g.loss_scale = 2;
  for (int v : samples) g.terms.push_back(match::marker_term(v, body.row(v).transpose(), 0.01));
  match::SolveOptions o;
  o.solve_scale = true;
  o.solve_pose = false;
  o.max_iterations = 10;
  match::solve_body(model, p, {g}, o);
  o.solve_pose = true;
  o.pose_sigma_rad = rig.shape_basis.cols() > 0 ? 0.35 : 0.15;
  o.max_iterations = 50;
  o.function_tolerance = 1e-13;
  o.parameter_tolerance = 1e-12;
  match::solve_body(model, p, {g}, o);
  body::BodyPose out;
  out.rotation = body::rotation_of(p.x.segment<3>(match::ParameterLayout::kRotation)) * p.base_rotation;
  out.translation = p.translation();
  out.joints.assign(static_cast<size_t>(rig.joint_count()), Eigen::Vector3d::Zero());
  for (int j = 1; j < rig.joint_count(); ++j) out.joints[static_cast<size_t>(j)] = p.x.segment<3>(model.layout().pose(j));
  return out;
}

// The largest angle between the two estimates' orientations of one body segment (the joints'
// rotations composed down the chain), degrees.
double segment_disagreement_deg(const body::BodyRig& rig, const body::BodyPose& a, const body::BodyPose& b) {
  std::vector<Eigen::Matrix3d> ga(a.joints.size(), a.rotation), gb(b.joints.size(), b.rotation);
  double worst = Eigen::AngleAxisd(a.rotation.transpose() * b.rotation).angle();
  for (size_t j = 1; j < a.joints.size(); ++j) {
    ga[j] = ga[static_cast<size_t>(rig.parent[j])] * body::rotation_of(a.joints[j]);
    gb[j] = gb[static_cast<size_t>(rig.parent[j])] * body::rotation_of(b.joints[j]);
    worst = std::max(worst, Eigen::AngleAxisd(ga[j].transpose() * gb[j]).angle());
  }
  return worst * 180 / M_PI;
}
}  // namespace

int main(int argc, char** argv) {
  int bodies = 40;
  double pose_deg = 15;
  std::uint64_t seed = 6100;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--bodies" && i + 1 < argc) bodies = std::atoi(argv[++i]);
    else if (a == "--pose" && i + 1 < argc) pose_deg = std::atof(argv[++i]);
    else if (a == "--seed" && i + 1 < argc) seed = std::strtoull(argv[++i], nullptr, 10);
    else {
      std::fprintf(stderr, "usage: bench_pose [--bodies N (40)] [--pose DEG (15)] [--seed S (6100)]\n");
      return 2;
    }
  }
  body::MakeHuman mh(body::find_makehuman_data());
  const store::TemplateRecord t = app::makehuman_template_record(mh);
  const body::BodyRig& rig = t.require_rig();
  auto t0 = std::chrono::steady_clock::now();
  const match::PoseEstimator estimator(rig, t.rest_positions, t.triangles);
  std::printf("preparing the estimator: %.1f ms\n", ms_since(t0));
  body::PopulationOptions po;
  po.seed = seed;
  po.pose_deg = pose_deg;
  std::vector<double> estimate_ms, unpose_ms, stance_mm, left_mm, rest_angle;
  std::vector<double> solver_ms, solver_left_mm, solver_rest_angle, apart_deg, apart_mm;
  for (int i = 0; i < bodies; ++i) {
    body::Person person = body::draw_person(po, i);
    const mesh::Points posed = body::realise_person(mh, person);
    person.pose.clear();
    const mesh::Points rest = body::realise_person(mh, person);
    t0 = std::chrono::steady_clock::now();
    body::BodyPose pose = estimator.estimate(posed);
    estimate_ms.push_back(ms_since(t0));
    t0 = std::chrono::steady_clock::now();
    const mesh::Points unposed = match::unpose(rig, posed, pose, t.rest_positions);
    unpose_ms.push_back(ms_since(t0));
    body::BodyPose rest_pose = estimator.estimate(rest);
    rest_angle.push_back(rest_pose.max_angle_deg());
    const mesh::Points unposed_rest = match::unpose(rig, rest, rest_pose, t.rest_positions);
    stance_mm.push_back(1000 * (posed - rest).rowwise().norm().mean());
    t0 = std::chrono::steady_clock::now();
    body::BodyPose by_solver = solver_pose(rig, t.rest_positions, t.triangles, posed);
    solver_ms.push_back(ms_since(t0));
    const mesh::Points solver_unposed = match::unpose(rig, posed, by_solver, t.rest_positions);
    body::BodyPose solver_rest = solver_pose(rig, t.rest_positions, t.triangles, rest);
    solver_rest_angle.push_back(solver_rest.max_angle_deg());
    solver_left_mm.push_back(1000 * (solver_unposed - match::unpose(rig, rest, solver_rest, t.rest_positions)).rowwise().norm().mean());
    apart_deg.push_back(segment_disagreement_deg(rig, pose, by_solver));
    apart_mm.push_back(1000 * (unposed - solver_unposed).rowwise().norm().mean());
    left_mm.push_back(1000 * (unposed - unposed_rest).rowwise().norm().mean());
  }
  std::printf("%d bodies posed up to %.0f degrees (seed %llu)\n", bodies, pose_deg, static_cast<unsigned long long>(seed));
  std::printf("  estimate: median %.2f ms, worst %.2f ms; unpose: median %.2f ms\n", median(estimate_ms),
              *std::max_element(estimate_ms.begin(), estimate_ms.end()), median(unpose_ms));
  std::printf("  posed vs rest: median %.1f mm; unposed vs unposed rest: median %.2f mm, worst %.2f mm\n", median(stance_mm),
              median(left_mm), *std::max_element(left_mm.begin(), left_mm.end()));
  std::printf("  a body at rest taken for a pose: median largest joint %.1f degrees, worst %.1f\n", median(rest_angle),
              *std::max_element(rest_angle.begin(), rest_angle.end()));
  std::printf("the two-stage solve it replaced:\n");
  std::printf("  estimate: median %.2f ms, worst %.2f ms\n", median(solver_ms), *std::max_element(solver_ms.begin(), solver_ms.end()));
  std::printf("  unposed vs unposed rest: median %.2f mm, worst %.2f mm\n", median(solver_left_mm),
              *std::max_element(solver_left_mm.begin(), solver_left_mm.end()));
  std::printf("  a body at rest taken for a pose: median largest joint %.1f degrees, worst %.1f\n", median(solver_rest_angle),
              *std::max_element(solver_rest_angle.begin(), solver_rest_angle.end()));
  std::printf("the two apart: a segment's orientation median %.1f degrees, worst %.1f; unposed bodies median %.2f mm, worst %.2f mm\n",
              median(apart_deg), *std::max_element(apart_deg.begin(), apart_deg.end()), median(apart_mm),
              *std::max_element(apart_mm.begin(), apart_mm.end()));
  return 0;
}
