// The articulated body model: a person's shape from the shape model (mean + components *
// weights), its joints where the rig's regressor puts them for that shape, and a pose (one
// rotation a major joint, about its centre, in the rest pose's world axes, after its parent's
// motion) applied by linear blend skinning; then a global rotation and translation.
//
//   x_v = s * R_g * sum_b w_vb * G_b(mu_v + U_v p) + t,   G_b = G_parent(b) * T(h_b) R_b T(-h_b)
//
// Evaluation gives each vertex and its analytic Jacobian with respect to every parameter
// (global rotation, translation, scale, joint rotations, shape weights; the scale, a log, is
// for bodies without a shape space, such as the template alone, and is held otherwise): what a Gauss-Newton or
// Levenberg-Marquardt solver needs, with no numerical differences. Rotations are axis-angle;
// the global rotation is a small one applied on top of a fixed base (the search's yaw
// hypothesis), so that no hypothesis sits near the axis-angle singularity at 180 degrees.
#pragma once
#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "body/pose.h"
#include "body/rig.h"
#include "mesh/mesh.h"

namespace bodyspace::match {

/// A shape model as plain arrays (the layer sits below store/ and model/'s records).
struct ShapeSpace {
  const Eigen::VectorXd* mean = nullptr;        ///< 3n
  const Eigen::MatrixXd* components = nullptr;  ///< 3n x k
  const Eigen::VectorXd* variances = nullptr;   ///< k
};

/// Where each parameter sits in the one parameter vector a solver moves.
struct ParameterLayout {
  int joints = 0;      ///< rig joints (joint 0, the root, has no rotation of its own)
  int components = 0;  ///< shape weights used
  static constexpr int kRotation = 0, kTranslation = 3, kScale = 6, kPose = 7;
  int pose(int joint) const { return kPose + 3 * (joint - 1); }  ///< joint >= 1
  int shape() const { return kPose + 3 * (joints - 1); }
  int size() const { return shape() + components; }
};

/// A body's parameters, as a solver moves them (axis-angle rotations, metres).
struct BodyParameters {
  Eigen::Matrix3d base_rotation = Eigen::Matrix3d::Identity();  ///< fixed; the global rotation is exp(x[0..3]) * base
  Eigen::VectorXd x;                                            ///< ParameterLayout::size()

  Eigen::Matrix3d global_rotation() const;
  Eigen::Vector3d translation() const { return x.segment<3>(ParameterLayout::kTranslation); }
  double scale() const { return std::exp(x(ParameterLayout::kScale)); }
  /// Joint j's rotation (identity for the root).
  Eigen::Matrix3d joint_rotation(int j) const;
};

/// SO(3)'s left Jacobian J_l (exp(phi + e) ~ exp(J_l e) exp(phi)); rotations of axis-angle
/// vectors are body::rotation_of (body/pose.h).
Eigen::Matrix3d left_jacobian(const Eigen::Vector3d& axis_angle);

class ArticulatedBody {
 public:
  /// \throw Error(usage) when the model and the rig have different vertex counts, or
  /// `components` exceeds the model's (0: all of them).
  ArticulatedBody(const ShapeSpace& model, const body::BodyRig& rig, int components = 0);

  const ParameterLayout& layout() const { return layout_; }
  const body::BodyRig& rig() const { return *rig_; }
  int vertex_count() const { return rig_->vertex_count(); }
  const Eigen::VectorXd& variances() const { return variances_; }  ///< the leading k
  /// Parameters at the mean shape, rest pose, identity placement.
  BodyParameters rest_parameters() const;

  /// What one evaluation point holds: the joints' motions and their derivatives. Computed
  /// once by set(), then read by any number of vertex evaluations (from any thread).
  struct State {
    Eigen::Matrix3d global = Eigen::Matrix3d::Identity(), global_jacobian = Eigen::Matrix3d::Identity();
    Eigen::Vector3d translation = Eigen::Vector3d::Zero();
    double scale = 1;
    Eigen::VectorXd shape;                 ///< k weights
    std::vector<Eigen::Matrix3d> linear;   ///< M_b, per joint (body frame)
    std::vector<Eigen::Vector3d> offset;   ///< c_b: G_b(x) = M_b x + c_b
    std::vector<Eigen::Vector3d> centre;   ///< posed joint centre, body frame
    std::vector<Eigen::Matrix3d> turn;     ///< M_parent(b) * J_l(theta_b): a joint rotation's effect
    std::vector<Eigen::MatrixXd> offset_shape;  ///< d c_b / d p (3 x k)
  };
  void set(const BodyParameters& p, State& s) const;

  /// Vertex v in the world.
  Eigen::Vector3d vertex(const State& s, int v) const;
  /// Vertex v and its Jacobian (3 x layout().size()), written into `jacobian` (resized once by the caller).
  Eigen::Vector3d vertex(const State& s, int v, Eigen::Ref<Eigen::Matrix<double, 3, Eigen::Dynamic>> jacobian) const;
  /// All vertices.
  mesh::Points positions(const State& s) const;
  /// The body at rest (shape only, no pose, no placement) for these weights.
  mesh::Points rest_body(const Eigen::VectorXd& shape) const;

 private:
  const Eigen::VectorXd* mean_;
  const Eigen::MatrixXd* components_;  ///< 3n x K; the leading k are used
  Eigen::VectorXd variances_;          ///< the leading k
  const body::BodyRig* rig_;
  ParameterLayout layout_;
  Eigen::MatrixXd centre_mean_;       ///< 3 x joints: h_b at the mean
  std::vector<Eigen::MatrixXd> centre_shape_;  ///< d h_b / d p (3 x k)
  std::vector<std::vector<int>> ancestors_;    ///< per joint: itself and its ancestors with a rotation
};

}  // namespace bodyspace::match
