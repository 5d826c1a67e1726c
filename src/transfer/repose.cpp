#include "transfer/repose.h"

#include "common/errors.h"

namespace bodyspace::transfer {

body::BonePositions body_bones(const body::Skeleton& skeleton, const JointRegressor& regressor, const mesh::Points& body) {
  const auto joints = regressor.apply(body);
  body::BonePositions out;
  const auto n = static_cast<Eigen::Index>(skeleton.bones.size());
  out.heads.resize(n, 3);
  out.tails.resize(n, 3);
  auto joint = [&](const std::string& name) {
    const auto it = joints.find(name);
    if (it == joints.end()) throw_data("the joint regressor has no joint '" + name + "' (run bodyspace skeleton learn)");
    return it->second;
  };
  for (Eigen::Index b = 0; b < n; ++b) {
    out.heads.row(b) = joint(skeleton.bones[static_cast<std::size_t>(b)].head_joint).transpose();
    out.tails.row(b) = joint(skeleton.bones[static_cast<std::size_t>(b)].tail_joint).transpose();
  }
  return out;
}

namespace {
// What skinning a body into a pose needs: its bones and the pose's rotation of each.
struct Rig {
  body::BonePositions bones;
  std::vector<Eigen::Matrix3d> rotations;
};
Rig rig(const mesh::Points& body, const Pose& pose, const std::string& source, const body::Skeleton& skeleton, const JointRegressor& regressor) {
  if (body.rows() != regressor.vertex_count)
    throw_usage("the body has " + std::to_string(body.rows()) + " vertices; the template has " + std::to_string(regressor.vertex_count) +
                " (only bodies in template topology can be reposed)");
  Rig r;
  r.rotations = pose_rotations(pose, skeleton, source);
  r.bones = body_bones(skeleton, regressor, body);
  return r;
}
}  // namespace

mesh::Points repose(const mesh::Points& body, const Pose& pose, const std::string& source, const body::Skeleton& skeleton,
                    const body::SkinWeights& weights, const JointRegressor& regressor) {
  const Rig r = rig(body, pose, source, skeleton, regressor);
  return body::skin(skeleton, weights, r.bones, r.rotations, body);
}

Reposed repose_checked(const mesh::Points& body, const mesh::Triangles& triangles, const Pose& pose, const std::string& source,
                       const body::Skeleton& skeleton, const body::SkinWeights& weights, const JointRegressor& regressor) {
  const Rig rg = rig(body, pose, source, skeleton, regressor);
  Reposed r;
  r.positions = body::skin(skeleton, weights, rg.bones, rg.rotations, body);
  const auto global = body::bone_transforms(skeleton, rg.bones, rg.rotations);
  // The blended linear part at each vertex (what LBS does to a small neighbourhood of it).
  const auto n = body.rows();
  std::vector<Eigen::Matrix3d> blend(static_cast<std::size_t>(n), Eigen::Matrix3d::Identity());
  for (Eigen::Index v = 0; v < n && v < weights.vertex_count(); ++v) {
    const int b0 = weights.offsets[static_cast<std::size_t>(v)], b1 = weights.offsets[static_cast<std::size_t>(v) + 1];
    if (b0 == b1) continue;
    Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
    for (int k = b0; k < b1; ++k) a += weights.weight[static_cast<std::size_t>(k)] * global[static_cast<std::size_t>(weights.bone[static_cast<std::size_t>(k)])].linear();
    blend[static_cast<std::size_t>(v)] = a;
  }
  for (Eigen::Index f = 0; f < triangles.rows(); ++f) {
    auto normal = [&](const mesh::Points& p) {
      const Eigen::Vector3d a = p.row(triangles(f, 0)).transpose(), b = p.row(triangles(f, 1)).transpose(), c = p.row(triangles(f, 2)).transpose();
      return Eigen::Vector3d((b - a).cross(c - a));
    };
    Eigen::Matrix3d a = Eigen::Matrix3d::Zero();
    for (int k = 0; k < 3; ++k) a += blend[static_cast<std::size_t>(triangles(f, k))];
    r.inverted += normal(r.positions).dot(a * normal(body)) < 0;
  }
  return r;
}

}  // namespace bodyspace::transfer
