#include "store/poses.h"

#include <nlohmann/json.hpp>

#include <string>

#include <Eigen/Geometry>

#include "common/errors.h"

namespace bodyspace::store {

void save_fit_pose(Connection& db, std::int64_t fit_id, const body::BodyRig& rig, const body::BodyPose& pose) {
  if (pose.joints.size() != static_cast<size_t>(rig.joint_count())) throw_internal("save_fit_pose: a pose of another rig");
  const Eigen::Vector3d r = body::axis_angle_of(pose.rotation);
  Statement st = db.prepare(
      "INSERT OR REPLACE INTO fit_poses (fit_id, rotation_x, rotation_y, rotation_z, translation_x, translation_y, translation_z, "
      "max_angle_deg, residual_m) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)");
  st.bind(1, fit_id).bind(2, r.x()).bind(3, r.y()).bind(4, r.z());
  st.bind(5, pose.translation.x()).bind(6, pose.translation.y()).bind(7, pose.translation.z());
  st.bind(8, pose.max_angle_deg()).bind(9, pose.residual_m);
  st.run("storing the pose of fit " + std::to_string(fit_id));
  Statement clear = db.prepare("DELETE FROM fit_joint_rotations WHERE fit_id = ?");
  clear.bind(1, fit_id);
  clear.run("storing the pose of fit " + std::to_string(fit_id));
  Statement joint = db.prepare("INSERT INTO fit_joint_rotations (fit_id, joint, x, y, z) VALUES (?, ?, ?, ?, ?)");
  for (int j = 1; j < rig.joint_count(); ++j) {
    const Eigen::Vector3d& a = pose.joints[static_cast<size_t>(j)];
    joint.reset();
    joint.bind(1, fit_id).bind(2, rig.joints[static_cast<size_t>(j)]).bind(3, a.x()).bind(4, a.y()).bind(5, a.z());
    joint.run("storing the pose of fit " + std::to_string(fit_id));
  }
}

void save_rest_pose(Connection& db, std::int64_t fit_id) {
  Statement st = db.prepare(
      "INSERT OR REPLACE INTO fit_poses (fit_id, rotation_x, rotation_y, rotation_z, translation_x, translation_y, translation_z, "
      "max_angle_deg, residual_m) VALUES (?, 0, 0, 0, 0, 0, 0, 0, 0)");
  st.bind(1, fit_id);
  st.run("storing the pose of fit " + std::to_string(fit_id));
}

std::optional<body::BodyPose> load_fit_pose(const Connection& db, std::int64_t fit_id, const body::BodyRig& rig) {
  return load_fit_poses(db, &fit_id, 1, rig).front();
}

std::vector<std::optional<body::BodyPose>> load_fit_poses(const Connection& db, const std::int64_t* ids, std::size_t count,
                                                           const body::BodyRig& rig) {
  std::vector<std::optional<body::BodyPose>> out(count);
  const std::string list = nlohmann::json(std::vector<std::int64_t>(ids, ids + count)).dump();
  Statement st = db.prepare(
      "SELECT j.key, p.rotation_x, p.rotation_y, p.rotation_z, p.translation_x, p.translation_y, p.translation_z, p.residual_m "
      "FROM json_each(?) j JOIN fit_poses p ON p.fit_id = j.value");
  st.bind(1, list);
  while (st.step()) {
    body::BodyPose p;
    p.rotation = body::rotation_of(Eigen::Vector3d(st.real(1), st.real(2), st.real(3)));
    p.translation = Eigen::Vector3d(st.real(4), st.real(5), st.real(6));
    p.residual_m = st.real(7);
    p.joints.assign(static_cast<size_t>(rig.joint_count()), Eigen::Vector3d::Zero());
    out[static_cast<size_t>(st.int64(0))] = std::move(p);
  }
  Statement js = db.prepare("SELECT j.key, r.joint, r.x, r.y, r.z FROM json_each(?) j JOIN fit_joint_rotations r ON r.fit_id = j.value");
  js.bind(1, list);
  while (js.step()) {
    const auto at = static_cast<size_t>(js.int64(0));
    if (!out[at]) continue;  // rotations of a fit whose pose row is gone: it has no pose
    const std::string name = js.text(1);
    const int j = rig.joint_index(name);
    if (j <= 0)
      throw Error(ErrorKind::database, db.path().string() + ": fit " + std::to_string(ids[at]) + "'s pose turns joint '" + name +
                                           "', which the template's rig does not have");
    out[at]->joints[static_cast<size_t>(j)] = Eigen::Vector3d(js.real(2), js.real(3), js.real(4));
  }
  return out;
}

std::vector<std::int64_t> fits_without_pose(const Connection& db, const std::vector<std::int64_t>& fit_ids) {
  std::vector<std::int64_t> out;
  Statement st = db.prepare("SELECT 1 FROM fit_poses WHERE fit_id = ?");
  for (std::int64_t id : fit_ids) {
    st.reset();
    st.bind(1, id);
    if (!st.step()) out.push_back(id);
  }
  return out;
}

}  // namespace bodyspace::store
