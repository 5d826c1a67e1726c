// A body's pose against its template's rig (body/rig.h): its placement and each joint's
// rotation. match/body_pose.h estimates it from a fit; store/poses.h keeps it.
#pragma once
#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Core>

namespace bodyspace::body {

struct BodyPose {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< the body's global rotation
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> joints;  ///< per rig joint, axis-angle (radians, rest world axes); the root's is zero
  double residual_m = 0;                ///< RMS distance of the posed reference to the body (its shape left over)

  /// The largest joint rotation, in degrees.
  double max_angle_deg() const {
    double m = 0;
    for (const Eigen::Vector3d& j : joints) m = std::max(m, j.norm());
    return m * 180 / M_PI;
  }
};

/// The rotation of an axis-angle vector (radians), and the axis-angle vector of a rotation
/// (angle in [0, pi]): how poses are written (joint rotations, the stored placement).
Eigen::Matrix3d rotation_of(const Eigen::Vector3d& axis_angle);
Eigen::Vector3d axis_angle_of(const Eigen::Matrix3d& rotation);

}  // namespace bodyspace::body
