#include "app/standard_posture.h"

#include "common/table.h"
#include "match/body_pose.h"

namespace bodyspace::app {

mesh::Points in_standard_posture(const body::BodyRig& rig, const mesh::Points& body, const body::BodyPose& pose, const mesh::Points& reference,
                                 std::string& posture) {
  posture = "standard posture: unposed from " + fixed(pose.max_angle_deg(), 1) + " degrees, to the template's stance";
  body::BodyPose copy = pose;
  return match::unpose(rig, body, copy, reference);
}

}  // namespace bodyspace::app
