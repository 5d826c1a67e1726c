// The MakeHuman skeleton (bones whose joints are centroids of base-mesh vertex sets), its
// skin weights, and linear blend skinning for small pose changes.
#pragma once
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "mesh/mesh.h"

namespace bodyspace::body {

struct Bone {
  std::string name;
  int parent = -1;          ///< index into Skeleton::bones, -1 for the root
  std::string head_joint;   ///< names into Skeleton::joints
  std::string tail_joint;
};

struct Skeleton {
  std::vector<Bone> bones;  ///< parents before children
  std::map<std::string, std::vector<int>> joints;  ///< joint -> base.obj vertex ids

  /// Index of a bone, or -1.
  int bone_index(const std::string& name) const;
};

/// Reads a `.mhskel` file (JSON).
/// \throw Error(input) naming the file and the bone or joint at fault: unknown parent,
///        a joint that lists no vertex or a vertex outside [0, vertex_count), cycles.
Skeleton read_skeleton(const std::filesystem::path& path, int vertex_count);

/// Joint positions of a body: the centroid of each joint's vertices in `full_positions`
/// (all base.obj vertices, helpers included, with the body's targets applied).
std::map<std::string, Eigen::Vector3d> joint_positions(const Skeleton& skeleton, const mesh::Points& full_positions);

/// Per bone: head and tail positions (rows in bone order).
struct BonePositions {
  mesh::Points heads;
  mesh::Points tails;
};
BonePositions bone_positions(const Skeleton& skeleton, const mesh::Points& full_positions);

/// Skin weights in compressed rows: vertex v is influenced by bones
/// `bone[offsets[v] .. offsets[v+1])` with `weight[...]`, weights summing to 1.
struct SkinWeights {
  std::vector<int> offsets;
  std::vector<int> bone;
  std::vector<double> weight;
  int vertex_count() const { return static_cast<int>(offsets.size()) - 1; }
};

/// Reads a `.mhw` file (JSON: bone -> [[vertex, weight], ...]); weights are normalised per
/// vertex. Bones the skeleton lacks are an error.
/// \throw Error(input) naming the file and the bone or vertex at fault.
SkinWeights read_skin_weights(const std::filesystem::path& path, const Skeleton& skeleton, int vertex_count);

/// Each bone's motion for the rotations (G_b below), in bone order.
std::vector<Eigen::Affine3d> bone_transforms(const Skeleton& skeleton, const BonePositions& rest_bones,
                                             const std::vector<Eigen::Matrix3d>& rotations);

/// Linear blend skinning. Each bone b turns by `rotations[b]` (world axes, rest pose)
/// about its rest head, after its parent's motion: G_b = G_parent * T(h_b) R_b T(-h_b).
/// Vertices without weights stay where they are. Rows of `rest` are vertices
/// 0..weights.vertex_count()-1 (extra rows are left unposed).
mesh::Points skin(const Skeleton& skeleton, const SkinWeights& weights, const BonePositions& rest_bones,
                  const std::vector<Eigen::Matrix3d>& rotations, const mesh::Points& rest);

}  // namespace bodyspace::body
