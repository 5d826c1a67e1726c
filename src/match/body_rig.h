// Building the articulated body's rig (body/rig.h) for a template: its skeleton's major
// joints, the joint regressor's rows for their centres, its skin weights gathered onto them.
#pragma once
#include "body/rig.h"
#include "body/skeleton.h"
#include "transfer/joint_regressor.h"

namespace bodyspace::match {

/// The rig for bodies in template topology (the first `vertex_count` vertices of the skin weights).
/// \throw Error(data) when the skeleton lacks a major joint or the regressor a joint centre it needs.
body::BodyRig make_rig(const body::Skeleton& skeleton, const body::SkinWeights& weights, const transfer::JointRegressor& regressor,
                 int vertex_count);

}  // namespace bodyspace::match
