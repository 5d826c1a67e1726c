// A fitted body's pose, and the body unposed to the template's rest pose.
//
// Allen et al. (2003) note that the pose differences their template fit copes with leak into
// the PCA components. Here each fit's pose is estimated (the rig's joint rotations that carry
// a reference body onto the fit, by the articulated solver on the fit's own vertices, which
// are in correspondence with the template's), and the fit is unposed by inverting its linear
// blend skinning, with its joints regressed from the unposed body itself (a fixed point, so
// that reposing the unposed body returns the fit). A model built from unposed fits describes
// identity rather than stance.
#pragma once
#include <vector>

#include <Eigen/Core>

#include "match/articulated_body.h"
#include "body/pose.h"
#include "body/rig.h"
#include "mesh/mesh.h"

namespace bodyspace::match {

/// Estimates the pose of `body` (template topology) against `reference` (a rest-pose body in
/// the same topology: the template, or a model's mean; `space`, when given, lets the
/// reference's shape follow the body's, which takes shape out of the estimate).
/// The placement returned is the one that reposes unpose(body) onto the body.
/// \throw Error(usage) when the body is not in the rig's topology.
body::BodyPose estimate_pose(const body::BodyRig& rig, const mesh::Points& reference, const mesh::Triangles& triangles, const mesh::Points& body,
                       const ShapeSpace* space = nullptr);

/// The body in the rig's rest pose, placed as the template stands (its root joint over the
/// reference's, its soles on the reference's floor); `pose.translation` is updated so that
/// repose(rest, pose) returns the body.
mesh::Points unpose(const body::BodyRig& rig, const mesh::Points& body, body::BodyPose& pose, const mesh::Points& reference);

/// A rest-pose body moved into a pose (joints regressed from the body itself).
mesh::Points repose(const body::BodyRig& rig, const mesh::Points& rest, const body::BodyPose& pose);

}  // namespace bodyspace::match
