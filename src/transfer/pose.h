// Poses for the template's skeleton, read from BVH (MakeHuman's poses/*.bvh): one rotation
// a bone, in the world axes of the rest pose (+Y up), as body::skin takes them.
#pragma once
#include <filesystem>
#include <map>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "body/skeleton.h"

namespace bodyspace::transfer {

struct Pose {
  std::map<std::string, Eigen::Matrix3d> rotations;  ///< bone -> rotation (bones absent: none)
};

/// Frame `frame` (0-based) of a BVH text. BVH's Z-up axes are turned into bodyspace's Y-up.
/// \throw Error(input) naming `source` and the line: malformed hierarchy or motion, too few
/// values, a frame that is not there.
Pose parse_bvh(std::string_view text, std::string_view source, int frame = 0);
Pose read_bvh(const std::filesystem::path& path, int frame = 0);

/// One rotation a skeleton bone (identity where the pose says nothing).
/// \throw Error(input) listing the pose's bones that the skeleton lacks.
std::vector<Eigen::Matrix3d> pose_rotations(const Pose& pose, const body::Skeleton& skeleton, const std::string& source);

}  // namespace bodyspace::transfer
