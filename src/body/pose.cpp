#include "body/pose.h"

#include <Eigen/Geometry>

namespace bodyspace::body {

Eigen::Matrix3d rotation_of(const Eigen::Vector3d& axis_angle) {
  const double angle = axis_angle.norm();
  // Near zero, the first-order form I + [a]x (the exact one divides by the angle).
  if (angle < 1e-12) {
    Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
    r(0, 1) = -axis_angle.z(), r(0, 2) = axis_angle.y();
    r(1, 0) = axis_angle.z(), r(1, 2) = -axis_angle.x();
    r(2, 0) = -axis_angle.y(), r(2, 1) = axis_angle.x();
    return r;
  }
  return Eigen::AngleAxisd(angle, axis_angle / angle).toRotationMatrix();
}

Eigen::Vector3d axis_angle_of(const Eigen::Matrix3d& rotation) {
  const Eigen::AngleAxisd aa(rotation);
  return aa.angle() * aa.axis();
}

}  // namespace bodyspace::body
