// A fitted body's pose, and the body unposed to the template's rest pose.
//
// Allen et al. (2003) note that the pose differences their template fit copes with leak into
// the PCA components. Here each fit's pose is estimated (the rig's joint rotations that carry
// a reference body onto the fit), and the fit is unposed by inverting its linear blend
// skinning, with its joints regressed from the unposed body itself (a fixed point, so that
// reposing the unposed body returns the fit). A model built from unposed fits describes
// identity rather than stance.
//
// The estimate is the articulated solver's (match/body_solver.h) on area-weighted samples of
// the fit's own vertices, which are in correspondence with the reference's, from the
// similarity that best carries the reference's samples onto them. A closed form (Procrustes
// per segment) was tried and left out: a tenth of the time, five times the stance left in
// an unposed body (docs/performance.md).
#pragma once
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "match/articulated_body.h"
#include "body/pose.h"
#include "body/rig.h"
#include "mesh/mesh.h"

namespace bodyspace::match {

/// What pose estimation prepares once per reference (the articulated model of it and its
/// samples), for estimating the poses of many bodies against it. It keeps references to
/// `rig` and `space`'s arrays, which must outlive it.
class PoseEstimator {
 public:
  /// `reference`: a rest-pose body in the rig's topology (the template, or a model's mean).
  /// `space`, when given, is the shape space the reference's shape follows (its mean is then
  /// the reference); otherwise the rig's generic shape basis about `reference`.
  /// \throw Error(usage) when the reference is not in the rig's topology.
  PoseEstimator(const body::BodyRig& rig, const mesh::Points& reference, const mesh::Triangles& triangles,
                const ShapeSpace* space = nullptr);
  ~PoseEstimator();
  PoseEstimator(PoseEstimator&&) noexcept;
  PoseEstimator& operator=(PoseEstimator&&) noexcept;

  /// The pose of `body` (the rig's topology): the placement returned is the one that reposes
  /// unpose(body) onto the body. Safe to call from several threads at once.
  /// \throw Error(usage) when the body is not in the rig's topology, Error(input) when it has
  ///        no extent or coordinates that are not finite (it has no pose).
  body::BodyPose estimate(const mesh::Points& body) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One body's pose: PoseEstimator(rig, reference, triangles, space).estimate(body).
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
