// Fits' estimated poses (migration 0003): placement and joint rotations, as rows.
#pragma once
#include <cstdint>
#include <optional>
#include <vector>

#include "body/pose.h"
#include "body/rig.h"
#include "store/sqlite.h"

namespace bodyspace::store {

/// Stores (replaces) the pose of a fit. \throw Error(database) when the fit is not there.
void save_fit_pose(Connection& db, std::int64_t fit_id, const body::BodyRig& rig, const body::BodyPose& pose);

/// Stores the rest pose for a fit that stands in it (a body synthesized from a model of unposed
/// bodies): the placement row alone, with no joint rows, since a joint with no row is unturned.
void save_rest_pose(Connection& db, std::int64_t fit_id);

/// The fit's pose, or nothing when none is stored.
/// \throw Error(database) naming the fit when a stored joint is not the rig's.
std::optional<body::BodyPose> load_fit_pose(const Connection& db, std::int64_t fit_id, const body::BodyRig& rig);

/// The stored poses of `count` fits (ids[0..count)), in their order, with two statements for
/// them all (what unposing a block of model members reads). nullopt where a fit has none.
std::vector<std::optional<body::BodyPose>> load_fit_poses(const Connection& db, const std::int64_t* ids, std::size_t count,
                                                           const body::BodyRig& rig);

/// Of these fits, those with no stored pose (in the order given).
std::vector<std::int64_t> fits_without_pose(const Connection& db, const std::vector<std::int64_t>& fit_ids);

}  // namespace bodyspace::store
