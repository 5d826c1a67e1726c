#include "body/skeleton.h"

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "common/errors.h"
#include "common/file_util.h"

namespace bodyspace::body {
namespace {
nlohmann::json parse_json_file(const std::filesystem::path& path) {
  try {
    return nlohmann::json::parse(read_file(path));
  } catch (const nlohmann::json::parse_error& e) {
    throw_input(path.string() + ": not valid JSON (byte " + std::to_string(e.byte) + ")");
  }
}
}  // namespace

int Skeleton::bone_index(const std::string& name) const {
  for (size_t i = 0; i < bones.size(); ++i)
    if (bones[i].name == name) return static_cast<int>(i);
  return -1;
}

Skeleton read_skeleton(const std::filesystem::path& path, int vertex_count) {
  const std::string src = path.string();
  const nlohmann::json j = parse_json_file(path);
  Skeleton sk;
  try {
    if (!j.contains("bones") || !j.contains("joints")) throw_input(src + ": skeleton needs 'bones' and 'joints'");
    for (const auto& [name, ids] : j.at("joints").items()) {
      std::vector<int> v = ids.get<std::vector<int>>();
      if (v.empty()) throw_input(src + ": joint '" + name + "' lists no vertex");
      for (int id : v)
        if (id < 0 || id >= vertex_count)
          throw_input(src + ": joint '" + name + "' names vertex " + std::to_string(id) + ", which does not exist");
      sk.joints[name] = std::move(v);
    }
    // Order bones parents-first (the JSON object has no meaningful order).
    struct Raw { std::string name, parent, head, tail; };
    std::vector<Raw> raw;
    for (const auto& [name, b] : j.at("bones").items()) {
      Raw r{name, b.contains("parent") && !b["parent"].is_null() ? b["parent"].get<std::string>() : "",
            b.at("head").get<std::string>(), b.at("tail").get<std::string>()};
      for (const std::string* jn : {&r.head, &r.tail})
        if (!sk.joints.count(*jn)) throw_input(src + ": bone '" + name + "' names joint '" + *jn + "', which is not defined");
      raw.push_back(std::move(r));
    }
    std::map<std::string, int> placed;
    while (placed.size() < raw.size()) {
      const size_t before = placed.size();
      for (const Raw& r : raw) {
        if (placed.count(r.name)) continue;
        if (!r.parent.empty() && !placed.count(r.parent)) continue;
        Bone b{r.name, r.parent.empty() ? -1 : placed[r.parent], r.head, r.tail};
        placed[r.name] = static_cast<int>(sk.bones.size());
        sk.bones.push_back(std::move(b));
      }
      if (placed.size() == before) {
        for (const Raw& r : raw)
          if (!placed.count(r.name))
            throw_input(src + ": bone '" + r.name + "' has parent '" + r.parent + "', which is missing or in a cycle");
      }
    }
  } catch (const nlohmann::json::exception& e) {
    throw_input(src + ": malformed skeleton: " + e.what());
  }
  return sk;
}

std::map<std::string, Eigen::Vector3d> joint_positions(const Skeleton& skeleton, const mesh::Points& full_positions) {
  std::map<std::string, Eigen::Vector3d> out;
  for (const auto& [name, ids] : skeleton.joints) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int id : ids) c += full_positions.row(id).transpose();
    out[name] = c / static_cast<double>(ids.size());
  }
  return out;
}

BonePositions bone_positions(const Skeleton& skeleton, const mesh::Points& full_positions) {
  BonePositions bp;
  const auto n = static_cast<Eigen::Index>(skeleton.bones.size());
  bp.heads.resize(n, 3);
  bp.tails.resize(n, 3);
  auto centroid = [&](const std::string& joint) {
    Eigen::RowVector3d c = Eigen::RowVector3d::Zero();
    const auto& ids = skeleton.joints.at(joint);
    for (int id : ids) c += full_positions.row(id);
    return Eigen::RowVector3d(c / static_cast<double>(ids.size()));
  };
  for (Eigen::Index b = 0; b < n; ++b) {
    bp.heads.row(b) = centroid(skeleton.bones[static_cast<size_t>(b)].head_joint);
    bp.tails.row(b) = centroid(skeleton.bones[static_cast<size_t>(b)].tail_joint);
  }
  return bp;
}

SkinWeights read_skin_weights(const std::filesystem::path& path, const Skeleton& skeleton, int vertex_count) {
  const std::string src = path.string();
  const nlohmann::json j = parse_json_file(path);
  std::vector<std::vector<std::pair<int, double>>> per_vertex(static_cast<size_t>(vertex_count));
  try {
    for (const auto& [bone, list] : j.at("weights").items()) {
      const int b = skeleton.bone_index(bone);
      if (b < 0) throw_input(src + ": weights for bone '" + bone + "', which the skeleton does not have");
      for (const auto& pair : list) {
        const int v = pair.at(0).get<int>();
        const double w = pair.at(1).get<double>();
        if (v < 0 || v >= vertex_count)
          throw_input(src + ": bone '" + bone + "' weighs vertex " + std::to_string(v) + ", which does not exist");
        if (!(w >= 0.0) || !std::isfinite(w))
          throw_input(src + ": bone '" + bone + "' has weight " + std::to_string(w) + " for vertex " + std::to_string(v));
        per_vertex[static_cast<size_t>(v)].emplace_back(b, w);
      }
    }
  } catch (const nlohmann::json::exception& e) {
    throw_input(src + ": malformed weights: " + e.what());
  }
  SkinWeights sw;
  sw.offsets.assign(1, 0);
  for (auto& list : per_vertex) {
    double total = 0;
    for (const auto& [b, w] : list) total += w;
    if (total > 0)
      for (const auto& [b, w] : list) {
        sw.bone.push_back(b);
        sw.weight.push_back(w / total);
      }
    sw.offsets.push_back(static_cast<int>(sw.bone.size()));
  }
  return sw;
}

std::vector<Eigen::Affine3d> bone_transforms(const Skeleton& skeleton, const BonePositions& rest_bones,
                                             const std::vector<Eigen::Matrix3d>& rotations) {
  if (rotations.size() != skeleton.bones.size()) throw_internal("skin: one rotation per bone is needed");
  std::vector<Eigen::Affine3d> global(skeleton.bones.size());
  for (size_t b = 0; b < skeleton.bones.size(); ++b) {
    const Eigen::Vector3d h = rest_bones.heads.row(static_cast<Eigen::Index>(b)).transpose();
    Eigen::Affine3d local = Eigen::Affine3d::Identity();
    local.translate(h);
    local.rotate(rotations[b]);
    local.translate(-h);
    const int p = skeleton.bones[b].parent;
    global[b] = p < 0 ? local : global[static_cast<size_t>(p)] * local;
  }
  return global;
}

mesh::Points skin(const Skeleton& skeleton, const SkinWeights& weights, const BonePositions& rest_bones,
                  const std::vector<Eigen::Matrix3d>& rotations, const mesh::Points& rest) {
  const std::vector<Eigen::Affine3d> global = bone_transforms(skeleton, rest_bones, rotations);
  mesh::Points posed = rest;
  const int n = std::min(weights.vertex_count(), static_cast<int>(rest.rows()));
  for (int v = 0; v < n; ++v) {
    const int begin = weights.offsets[static_cast<size_t>(v)], end = weights.offsets[static_cast<size_t>(v) + 1];
    if (begin == end) continue;
    const Eigen::Vector3d x = rest.row(v).transpose();
    Eigen::Vector3d y = Eigen::Vector3d::Zero();
    for (int k = begin; k < end; ++k)
      y += weights.weight[static_cast<size_t>(k)] * (global[static_cast<size_t>(weights.bone[static_cast<size_t>(k)])] * x);
    posed.row(v) = y.transpose();
  }
  return posed;
}

}  // namespace bodyspace::body
