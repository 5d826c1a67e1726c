// Bodies with known joints, from the MakeHuman model: what the joint regressor learns from
// and is scored on. Each person of a seeded population, in rest pose, with the joints
// MakeHuman's rig gives it (centroids of base-mesh vertices, helpers included).
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "body/makehuman.h"
#include "transfer/joint_regressor.h"

namespace bodyspace::transfer {

struct JointSet {
  std::vector<mesh::Points> bodies;  ///< template topology, rest pose
  std::vector<std::map<std::string, Eigen::Vector3d>> joints;
};

/// `count` people of the population seeded `seed` (both sexes), on every core.
JointSet makehuman_joint_set(body::MakeHuman& model, int count, std::uint64_t seed);

/// Joint errors of a regressor on a set, millimetres.
struct JointErrors {
  double mean_mm = 0, p95_mm = 0, max_mm = 0;
  std::string worst_joint;
  std::size_t joints = 0, bodies = 0;
};
JointErrors joint_errors(const JointRegressor& r, const JointSet& set);

}  // namespace bodyspace::transfer
