#include "match/articulated_body.h"

#include <cmath>

#include <Eigen/Geometry>

#include "common/errors.h"

namespace bodyspace::match {
namespace {
Eigen::Matrix3d hat(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}
}  // namespace

Eigen::Matrix3d left_jacobian(const Eigen::Vector3d& phi) {
  const double t = phi.norm();
  const Eigen::Matrix3d K = hat(phi);
  if (t < 1e-6) return Eigen::Matrix3d::Identity() + 0.5 * K + K * K / 6.0;
  return Eigen::Matrix3d::Identity() + (1 - std::cos(t)) / (t * t) * K + (t - std::sin(t)) / (t * t * t) * K * K;
}

Eigen::Matrix3d BodyParameters::global_rotation() const {
  return body::rotation_of(x.segment<3>(ParameterLayout::kRotation)) * base_rotation;
}

Eigen::Matrix3d BodyParameters::joint_rotation(int j) const {
  if (j == 0) return Eigen::Matrix3d::Identity();
  return body::rotation_of(x.segment<3>(ParameterLayout::kPose + 3 * (j - 1)));
}

ArticulatedBody::ArticulatedBody(const ShapeSpace& model, const body::BodyRig& rig, int components)
    : mean_(model.mean), components_(model.components), rig_(&rig) {
  if (!model.mean || !model.components || !model.variances || model.components->rows() != model.mean->size() ||
      model.variances->size() != model.components->cols())
    throw_internal("articulated body: inconsistent shape model");
  const auto n = model.mean->size() / 3;
  if (n != rig.vertex_count())
    throw_usage("the model has " + std::to_string(n) + " vertices and the template's rig " + std::to_string(rig.vertex_count()) +
                ": the model belongs to another template");
  const auto available = static_cast<int>(model.components->cols());
  if (components < 0 || components > available)
    throw_usage("asked for " + std::to_string(components) + " components of a model with " + std::to_string(available));
  const int k = components == 0 ? available : components;
  variances_ = model.variances->head(k);
  layout_.joints = rig.joint_count();
  layout_.components = k;
  const int J = rig.joint_count();
  centre_mean_ = Eigen::MatrixXd::Zero(3, J);
  centre_shape_.assign(static_cast<size_t>(J), Eigen::MatrixXd::Zero(3, k));
  for (int j = 0; j < J; ++j)
    for (int e = rig.head_offsets[static_cast<size_t>(j)]; e < rig.head_offsets[static_cast<size_t>(j) + 1]; ++e) {
      const Eigen::Index v = rig.head_vertex[static_cast<size_t>(e)];
      const double w = rig.head_weight[static_cast<size_t>(e)];
      centre_mean_.col(j) += w * model.mean->segment<3>(3 * v);
      centre_shape_[static_cast<size_t>(j)] += w * model.components->block(3 * v, 0, 3, k);
    }
  ancestors_.resize(static_cast<size_t>(J));
  for (int j = 0; j < J; ++j)
    for (int a = j; a > 0; a = rig.parent[static_cast<size_t>(a)]) ancestors_[static_cast<size_t>(j)].push_back(a);
}

BodyParameters ArticulatedBody::rest_parameters() const {
  BodyParameters p;
  p.x = Eigen::VectorXd::Zero(layout_.size());
  return p;
}

void ArticulatedBody::set(const BodyParameters& p, State& s) const {
  if (p.x.size() != layout_.size()) throw_internal("articulated body: parameter vector of the wrong size");
  const int J = layout_.joints, k = layout_.components;
  const Eigen::Vector3d rg = p.x.segment<3>(ParameterLayout::kRotation);
  s.scale = p.scale();
  s.global = s.scale * body::rotation_of(rg) * p.base_rotation;
  s.global_jacobian = left_jacobian(rg);
  s.translation = p.translation();
  s.shape = p.x.segment(layout_.shape(), k);
  s.linear.resize(static_cast<size_t>(J));
  s.offset.resize(static_cast<size_t>(J));
  s.centre.resize(static_cast<size_t>(J));
  s.turn.resize(static_cast<size_t>(J));
  s.offset_shape.resize(static_cast<size_t>(J));
  for (int b = 0; b < J; ++b) {
    const auto bi = static_cast<size_t>(b);
    const Eigen::Vector3d h = centre_mean_.col(b) + centre_shape_[bi] * s.shape;
    if (b == 0) {
      s.linear[0].setIdentity();
      s.offset[0].setZero();
      s.centre[0] = h;
      s.turn[0].setZero();
      s.offset_shape[0] = Eigen::MatrixXd::Zero(3, k);
      continue;
    }
    const auto pi = static_cast<size_t>(rig_->parent[bi]);
    const Eigen::Vector3d theta = p.x.segment<3>(layout_.pose(b));
    const Eigen::Matrix3d R = body::rotation_of(theta);
    const Eigen::Matrix3d& Mp = s.linear[pi];
    s.linear[bi] = Mp * R;
    s.offset[bi] = s.offset[pi] + Mp * (h - R * h);
    s.centre[bi] = Mp * h + s.offset[pi];
    s.turn[bi] = Mp * left_jacobian(theta);
    s.offset_shape[bi] = s.offset_shape[pi] + Mp * (Eigen::Matrix3d::Identity() - R) * centre_shape_[bi];
  }
}

Eigen::Vector3d ArticulatedBody::vertex(const State& s, int v) const {
  const int k = layout_.components;
  const Eigen::Vector3d r = mean_->segment<3>(3 * static_cast<Eigen::Index>(v)) + components_->block(3 * static_cast<Eigen::Index>(v), 0, 3, k) * s.shape;
  Eigen::Vector3d y = Eigen::Vector3d::Zero();
  for (int e = rig_->skin_offsets[static_cast<size_t>(v)]; e < rig_->skin_offsets[static_cast<size_t>(v) + 1]; ++e) {
    const auto b = static_cast<size_t>(rig_->skin_joint[static_cast<size_t>(e)]);
    y += rig_->skin_weight[static_cast<size_t>(e)] * (s.linear[b] * r + s.offset[b]);
  }
  return s.global * y + s.translation;
}

Eigen::Vector3d ArticulatedBody::vertex(const State& s, int v, Eigen::Ref<Eigen::Matrix<double, 3, Eigen::Dynamic>> jac) const {
  const int k = layout_.components;
  const auto row = 3 * static_cast<Eigen::Index>(v);
  const auto U = components_->block(row, 0, 3, k);
  const Eigen::Vector3d r = mean_->segment<3>(row) + U * s.shape;
  jac.setZero();
  Eigen::Vector3d y = Eigen::Vector3d::Zero();
  auto shape_block = jac.middleCols(layout_.shape(), k);
  for (int e = rig_->skin_offsets[static_cast<size_t>(v)]; e < rig_->skin_offsets[static_cast<size_t>(v) + 1]; ++e) {
    const auto b = static_cast<size_t>(rig_->skin_joint[static_cast<size_t>(e)]);
    const double w = rig_->skin_weight[static_cast<size_t>(e)];
    const Eigen::Vector3d yb = s.linear[b] * r + s.offset[b];
    y += w * yb;
    // A joint's rotation turns everything below it about its centre: d yb = -(yb - c_a)^ turn_a.
    for (int a : ancestors_[b])
      jac.middleCols<3>(layout_.pose(a)).noalias() -= w * hat(yb - s.centre[static_cast<size_t>(a)]) * s.turn[static_cast<size_t>(a)];
    shape_block.noalias() += w * (s.linear[b] * U + s.offset_shape[b]);
  }
  // Into the world: every body-frame derivative turns with the global rotation.
  const auto tail = layout_.size() - ParameterLayout::kPose;
  for (Eigen::Index c = ParameterLayout::kPose; c < ParameterLayout::kPose + tail; ++c) {
    const Eigen::Vector3d col = jac.col(c);
    jac.col(c) = s.global * col;
  }
  const Eigen::Vector3d world = s.global * y;
  jac.middleCols<3>(ParameterLayout::kRotation) = -hat(world) * s.global_jacobian;
  jac.middleCols<3>(ParameterLayout::kTranslation).setIdentity();
  jac.col(ParameterLayout::kScale) = world;
  return world + s.translation;
}

mesh::Points ArticulatedBody::positions(const State& s) const {
  mesh::Points out(vertex_count(), 3);
  for (int v = 0; v < vertex_count(); ++v) out.row(v) = vertex(s, v).transpose();
  return out;
}

mesh::Points ArticulatedBody::rest_body(const Eigen::VectorXd& shape) const {
  const Eigen::VectorXd x = *mean_ + components_->leftCols(layout_.components) * shape;
  return Eigen::Map<const mesh::Points>(x.data(), x.size() / 3, 3);
}


}  // namespace bodyspace::match
