// The rig of the articulated body: the template skeleton's major joints (pelvis, spine, neck,
// head, clavicles, shoulders, elbows, wrists, hips, knees, ankles), where each joint's centre
// lies as a sparse combination of body vertices (the joint regressor's rows), and the
// template's skin weights gathered onto those joints. A minor bone (a finger, a facial bone,
// the second segment of a limb) turns with its nearest major ancestor, which is exactly linear
// blend skinning with the minor bones' rotations left at identity. It lives with the body
// (the template record keeps one, store/rig_codec.h writes it); match/ builds it (make_rig)
// and poses bodies with it.
#pragma once
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "mesh/mesh.h"

namespace bodyspace::body {

struct BodyRig {
  /// Joint names (the skeleton's bone names). Joint 0 is the root: it does not turn on its
  /// own (the body's global rotation does that); every other joint has a rotation.
  std::vector<std::string> joints;
  std::vector<int> parent;  ///< -1 for the root; parents come before children
  /// Joint j's centre (its bone's head): sum of head_weight * body vertex over
  /// head_offsets[j] .. head_offsets[j+1].
  std::vector<int> head_offsets;
  std::vector<int> head_vertex;
  std::vector<double> head_weight;
  /// Vertex v moves with joints skin_joint[skin_offsets[v] .. skin_offsets[v+1]), weights summing to 1.
  std::vector<int> skin_offsets;
  std::vector<int> skin_joint;
  std::vector<double> skin_weight;
  /// A generic shape space of the template: the template maker's own shape directions
  /// (MakeHuman's macro and measure modifiers), orthonormal columns (3n x b) with the variance
  /// along each. Pose estimation lets the reference's shape follow the body's along them, so
  /// that a body's shape is not taken for its pose (without them a man's torso against the
  /// neutral template turned the spine by 60-90 degrees, measured). May be empty.
  Eigen::MatrixXd shape_basis;
  Eigen::VectorXd shape_variances;

  int vertex_count() const { return static_cast<int>(skin_offsets.size()) - 1; }
  int joint_count() const { return static_cast<int>(joints.size()); }
  /// Index of a joint, or -1.
  int joint_index(std::string_view name) const;
  /// \throw Error(usage) naming the joint and listing the rig's joints, when it has none of that name.
  int require_joint(std::string_view name) const;
  /// \throw Error(data) naming `what` when the arrays disagree (sizes, indices, parents after children).
  void validate(const std::string& what) const;
};

/// The joint centres of a body in the rig's topology (rows: rig joints).
mesh::Points joint_centres(const BodyRig& rig, const mesh::Points& body);

/// For each vertex, the rig joint that carries most of its skin weight (what part of the body it is on).
std::vector<int> dominant_joints(const BodyRig& rig);

/// The major joints the rig keeps, parents first ("root" first).
const std::vector<std::string>& major_joints();

/// Sets the rig's shape basis from raw displacement directions (3n x b, one body's change
/// each): orthonormalised in order (thin QR), each keeping the variance of its own part.
void set_shape_basis(BodyRig& rig, const Eigen::MatrixXd& directions);

}  // namespace bodyspace::body
