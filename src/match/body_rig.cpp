#include "match/body_rig.h"

#include <algorithm>
#include <map>

#include "common/errors.h"

namespace bodyspace::match {

body::BodyRig make_rig(const body::Skeleton& skeleton, const body::SkinWeights& weights, const transfer::JointRegressor& regressor,
                 int vertex_count) {
  if (weights.vertex_count() < vertex_count)
    throw_data("the skin weights cover " + std::to_string(weights.vertex_count()) + " vertices, the template has " +
               std::to_string(vertex_count));
  if (regressor.vertex_count != vertex_count)
    throw_data("the joint regressor is for " + std::to_string(regressor.vertex_count) + " vertices, the template has " +
               std::to_string(vertex_count));
  body::BodyRig rig;
  // Each skeleton bone's major joint: itself when major, else its nearest major ancestor.
  std::vector<int> major_of(skeleton.bones.size(), -1);
  for (const std::string& name : body::major_joints())
    if (skeleton.bone_index(name) < 0) throw_data("the skeleton has no bone '" + name + "', which the articulated model needs");
  for (size_t b = 0; b < skeleton.bones.size(); ++b) {
    const body::Bone& bone = skeleton.bones[b];
    const auto it = std::find(body::major_joints().begin(), body::major_joints().end(), bone.name);
    if (it != body::major_joints().end()) {
      rig.parent.push_back(bone.parent < 0 ? -1 : major_of[static_cast<size_t>(bone.parent)]);
      major_of[b] = static_cast<int>(rig.joints.size());
      rig.joints.push_back(bone.name);
    } else {
      major_of[b] = bone.parent < 0 ? -1 : major_of[static_cast<size_t>(bone.parent)];
    }
  }
  if (rig.joints.empty() || rig.joints.front() != "root")
    throw_data("the skeleton's first major bone is '" + (rig.joints.empty() ? std::string() : rig.joints.front()) + "', not the root");
  for (size_t b = 0; b < skeleton.bones.size(); ++b)
    if (major_of[b] < 0) throw_data("bone '" + skeleton.bones[b].name + "' has no major ancestor");
  // Joint centres: the regressor's rows for each major bone's head joint.
  std::map<std::string, int> row;
  for (size_t j = 0; j < regressor.joints.size(); ++j) row[regressor.joints[j]] = static_cast<int>(j);
  rig.head_offsets.push_back(0);
  for (const std::string& name : rig.joints) {
    const std::string& head = skeleton.bones[static_cast<size_t>(skeleton.bone_index(name))].head_joint;
    const auto it = row.find(head);
    if (it == row.end()) throw_data("the joint regressor has no joint '" + head + "' (the head of bone '" + name + "')");
    // Normalised as JointRegressor::apply does, so that a moved body moves its joints exactly.
    const int k0 = regressor.offsets[static_cast<size_t>(it->second)], k1 = regressor.offsets[static_cast<size_t>(it->second) + 1];
    double sum = 0;
    for (int k = k0; k < k1; ++k) sum += regressor.weight[static_cast<size_t>(k)];
    if (!(sum > 0)) throw_data("the joint regressor's joint '" + head + "' has no weight");
    for (int k = k0; k < k1; ++k) {
      rig.head_vertex.push_back(regressor.vertex[static_cast<size_t>(k)]);
      rig.head_weight.push_back(regressor.weight[static_cast<size_t>(k)] / sum);
    }
    rig.head_offsets.push_back(static_cast<int>(rig.head_vertex.size()));
  }
  // Skin weights gathered onto the major joints.
  rig.skin_offsets.reserve(static_cast<size_t>(vertex_count) + 1);
  rig.skin_offsets.push_back(0);
  std::vector<double> gathered(rig.joints.size(), 0.0);
  for (int v = 0; v < vertex_count; ++v) {
    std::fill(gathered.begin(), gathered.end(), 0.0);
    for (int k = weights.offsets[static_cast<size_t>(v)]; k < weights.offsets[static_cast<size_t>(v) + 1]; ++k)
      gathered[static_cast<size_t>(major_of[static_cast<size_t>(weights.bone[static_cast<size_t>(k)])])] += weights.weight[static_cast<size_t>(k)];
    double total = 0;
    for (double w : gathered) total += w;
    if (total <= 0) gathered[0] = total = 1;  // an unweighted vertex moves with the body
    for (size_t j = 0; j < gathered.size(); ++j)
      if (gathered[j] > 0) {
        rig.skin_joint.push_back(static_cast<int>(j));
        rig.skin_weight.push_back(gathered[j] / total);
      }
    rig.skin_offsets.push_back(static_cast<int>(rig.skin_joint.size()));
  }
  rig.validate("the articulated rig");
  return rig;
}

}  // namespace bodyspace::match
