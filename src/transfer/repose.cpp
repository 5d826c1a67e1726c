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

mesh::Points repose(const mesh::Points& body, const Pose& pose, const std::string& source, const body::Skeleton& skeleton,
                    const body::SkinWeights& weights, const JointRegressor& regressor) {
  if (body.rows() != regressor.vertex_count)
    throw_usage("the body has " + std::to_string(body.rows()) + " vertices; the template has " + std::to_string(regressor.vertex_count) +
                " (only bodies in template topology can be reposed)");
  const auto rotations = pose_rotations(pose, skeleton, source);
  return body::skin(skeleton, weights, body_bones(skeleton, regressor, body), rotations, body);
}

}  // namespace bodyspace::transfer
