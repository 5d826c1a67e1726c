// Skeleton transfer (Allen et al. 2003, section 4.6): joint positions for any body in
// template topology, as sparse non-negative combinations of its vertices. MakeHuman defines
// each joint as the centroid of base-mesh vertices, mostly helper geometry a fitted body
// does not have; so the combinations are learnt, by non-negative least squares, from a
// population whose joints are known, over candidate vertices near each joint, with the
// weights summing to one (a moved body moves its joints with it).
#pragma once
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "mesh/mesh.h"

namespace bodyspace::transfer {

struct JointRegressor {
  std::vector<std::string> joints;  ///< names (the skeleton's joints)
  std::vector<int> offsets;         ///< joint j uses entries offsets[j] .. offsets[j+1]
  std::vector<int> vertex;
  std::vector<double> weight;
  int vertex_count = 0;             ///< of the bodies it applies to

  /// The joints of a body. \throw Error(usage) when the body has another vertex count.
  std::map<std::string, Eigen::Vector3d> apply(const mesh::Points& body) const;
  std::size_t nonzeros() const { return weight.size(); }
};

struct RegressorOptions {
  int candidates = 96;    ///< nearest template vertices offered to each joint
  int directions = 64;    ///< and the nearest vertex in each of this many directions around it
  double sum_weight = 10;  ///< how hard the weights are held to sum to one
};

/// Learns from bodies (template topology, rest pose) and their joints. `reference` is the
/// body whose joints choose the candidates (the neutral template).
/// \throw Error(usage) with no bodies, or bodies and joints of different counts.
JointRegressor learn_joint_regressor(const std::vector<mesh::Points>& bodies,
                                     const std::vector<std::map<std::string, Eigen::Vector3d>>& joints, const mesh::Points& reference,
                                     const std::map<std::string, Eigen::Vector3d>& reference_joints, const RegressorOptions& options = {});

/// As CSV: `joint,vertex,weight` lines after a header. \throw Error(input) naming the
/// source and line when malformed (a vertex outside [0, vertex_count), a bad number).
std::string regressor_csv(const JointRegressor& r);
JointRegressor parse_regressor_csv(std::string_view csv, std::string_view source, int vertex_count);

/// The project's regressor for the MakeHuman template (data/joint_regressor.csv, compiled
/// in; `bodyspace skeleton learn` makes it).
const JointRegressor& default_joint_regressor();

}  // namespace bodyspace::transfer
