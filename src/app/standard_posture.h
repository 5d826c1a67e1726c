// Measuring a posed body in the standard posture (`bodyspace measure --standard-posture`).
// ISO 7250-1 and ISO 8559-1 define their measurements on a person standing in a standard
// posture; a scan taken with an arm raised or a knee bent measures short or long. Here the
// body's pose is estimated against the template (match::PoseEstimator) and the body unposed to
// the template's stance (match::unpose) before it is measured.
//
// The template's stance is not the person's own: the estimator also gives a body standing at
// rest joint rotations of 9-18 degrees (its shape carries its shoulders and arms differently
// from the template's), so a threshold on the estimated angle cannot tell a posed body from one
// standing as it should, and unposing moves what hangs on the shoulders and neck with the
// template's (bench_measure's posed set against the same people at rest, 12 bodies posed 10-15
// degrees: ISO 20685-1 passes 6 of 26 measured as posed, 15 of 26 unposed; the acromion
// height 25 mm high, the cervicale 11, the back's width and length off; docs/measurements.md).
// So it is the user's choice, for posed bodies, and the stored measurements are taken on the
// body as stored.
#pragma once
#include <optional>
#include <string>

#include "body/pose.h"
#include "body/rig.h"
#include "mesh/mesh.h"

namespace bodyspace::app {

/// `body` unposed to the rig's rest pose by `pose`; `posture` says so ("standard posture:
/// unposed from 12.3 degrees, to the template's stance").
mesh::Points in_standard_posture(const body::BodyRig& rig, const mesh::Points& body, const body::BodyPose& pose, const mesh::Points& reference,
                                 std::string& posture);

}  // namespace bodyspace::app
