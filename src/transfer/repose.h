// Reposing (Allen et al. 2003, section 4.6): any body in template topology gets the
// template's skeleton (its joints regressed from the body) and skin weights (shared, as the
// vertices are), and linear blend skinning moves it into a pose.
#pragma once
#include "body/skeleton.h"
#include "transfer/joint_regressor.h"
#include "transfer/pose.h"

namespace bodyspace::transfer {

/// The bones of a body: head and tail of each skeleton bone from its regressed joints.
/// \throw Error(data) when the regressor lacks a joint a bone names.
body::BonePositions body_bones(const body::Skeleton& skeleton, const JointRegressor& regressor, const mesh::Points& body);

/// The body in the pose. \throw Error(usage) for a body not in template topology, and
/// Error(input) for a pose naming bones the skeleton lacks (`source` names the pose).
mesh::Points repose(const mesh::Points& body, const Pose& pose, const std::string& source, const body::Skeleton& skeleton,
                    const body::SkinWeights& weights, const JointRegressor& regressor);

/// A reposed body with what it took: the skinning's own count of triangles it turned inside
/// out (a face is inverted when its posed normal points against its rest normal carried by
/// the blended motion of its corners, so that a turned limb is not counted).
struct Reposed {
  mesh::Points positions;
  int inverted = 0;
};
Reposed repose_checked(const mesh::Points& body, const mesh::Triangles& triangles, const Pose& pose, const std::string& source,
                       const body::Skeleton& skeleton, const body::SkinWeights& weights, const JointRegressor& regressor);

}  // namespace bodyspace::transfer
