#include "app/member_bodies.h"

#include "common/progress.h"

#include "common/errors.h"
#include "common/parallel.h"
#include "store/body_rows.h"
#include "store/poses.h"

namespace bodyspace::app {

MemberBodies::MemberBodies(const store::Connection& db, std::int64_t template_id, std::vector<std::int64_t> fit_ids, bool unposed)
    : db_(db),
      template_(store::load_template(db, template_id)),
      codec_(template_.rest_positions, template_.triangles),
      fit_ids_(std::move(fit_ids)),
      unposed_(unposed) {
  if (unposed_) template_.require_rig();
}

MemberBodies::MemberBodies(const store::Connection& db, std::int64_t template_id, std::vector<std::string> payloads,
                           std::vector<char> raw, std::vector<std::int64_t> fit_ids, bool unposed)
    : db_(db),
      template_(store::load_template(db, template_id)),
      codec_(template_.rest_positions, template_.triangles),
      fit_ids_(std::move(fit_ids)),
      payloads_(std::move(payloads)),
      raw_(std::move(raw)),
      unposed_(unposed) {
  if (raw_.size() != payloads_.size() || (!fit_ids_.empty() && fit_ids_.size() != payloads_.size()))
    throw_internal("MemberBodies: payloads, raw flags and fit ids disagree");
  if (unposed_) template_.require_rig();
}

Eigen::Index MemberBodies::count() const {
  return static_cast<Eigen::Index>(payloads_.empty() ? fit_ids_.size() : payloads_.size());
}

std::string MemberBodies::what(Eigen::Index i, const std::string& subject) const {
  if (payloads_.empty()) {
    const std::int64_t id = fit_ids_[static_cast<size_t>(i)];
    return db_.path().string() + ": " + (subject.empty() ? "fit " + std::to_string(id) : store::fit_label(id, subject));
  }
  return "the mesh of row " + std::to_string(i + 1);
}

void MemberBodies::decode(Eigen::Index first, Eigen::Index rows, body::BodyMatrix& out) const {
  if (first < 0 || rows < 0 || first + rows > count()) throw_internal("MemberBodies::read: rows out of range");
  std::vector<store::BodyBytes> views(static_cast<size_t>(rows));
  std::vector<std::string> blobs, subjects(static_cast<size_t>(rows));
  if (payloads_.empty()) {
    // One statement for the block; the blobs are copied out (a view lasts only until the next
    // step), then decoded on every core.
    store::Statement st = db_.prepare(
        "SELECT f.positions, s.external_id FROM fits f JOIN subjects s ON s.id = f.subject_id WHERE f.id = ?");
    blobs.resize(static_cast<size_t>(rows));
    for (Eigen::Index r = 0; r < rows; ++r) {
      const std::int64_t id = fit_ids_[static_cast<size_t>(first + r)];
      st.reset();
      st.bind(1, id);
      if (!st.step("reading fit " + std::to_string(id)))
        throw Error(ErrorKind::database, db_.path().string() + ": fit " + std::to_string(id) + " is not in the database");
      blobs[static_cast<size_t>(r)] = std::string(st.blob(0));
      subjects[static_cast<size_t>(r)] = st.text(1);
      views[static_cast<size_t>(r)].bytes = blobs[static_cast<size_t>(r)];
    }
  } else {
    for (Eigen::Index r = 0; r < rows; ++r) {
      views[static_cast<size_t>(r)] = {payloads_[static_cast<size_t>(first + r)], raw_[static_cast<size_t>(first + r)] != 0};
    }
  }
  store::decode_bodies(codec_, views, out, [&](std::size_t r) { return what(first + static_cast<Eigen::Index>(r), subjects[r]); });
}

int MemberBodies::prepare_poses(store::Connection& writer, bool progress) {
  poses_ready_ = true;
  if (!unposed_) return 0;
  const body::BodyRig& rig = template_.require_rig();
  const Eigen::Index n = template_.rest_positions.rows();
  // The members whose pose must be estimated, and where each goes.
  std::vector<Eigen::Index> todo;
  if (payloads_.empty() || fit_ids_.size() == payloads_.size()) {
    const std::vector<std::int64_t> missing = store::fits_without_pose(db_, fit_ids_);
    std::size_t next = 0;
    for (Eigen::Index i = 0; i < count() && next < missing.size(); ++i)
      if (fit_ids_[static_cast<size_t>(i)] == missing[next]) todo.push_back(i), ++next;
  } else {
    for (Eigen::Index i = 0; i < count(); ++i) todo.push_back(i);
    held_poses_.assign(static_cast<size_t>(count()), std::nullopt);
  }
  const bool stored = held_poses_.empty();
  constexpr Eigen::Index kBlock = 64;
  body::BodyMatrix one;
  std::vector<body::BodyPose> poses;
  Progress shown("estimating the members' poses", static_cast<long>(todo.size()), progress);
  const match::PoseEstimator estimator(rig, template_.rest_positions, template_.triangles);
  for (std::size_t at = 0; at < todo.size(); at += kBlock) {
    const std::size_t rows = std::min<std::size_t>(kBlock, todo.size() - at);
    body::BodyMatrix block(static_cast<Eigen::Index>(rows), dimension());
    for (std::size_t r = 0; r < rows; ++r) {
      decode(todo[at + r], 1, one);
      block.row(static_cast<Eigen::Index>(r)) = one.row(0);
    }
    poses.assign(rows, body::BodyPose());
    parallel_for(static_cast<std::int64_t>(rows), 0, [&](std::int64_t r, int) {
      const auto row = block.row(r);
      const mesh::Points body = Eigen::Map<const mesh::Points>(row.data(), n, 3);
      poses[static_cast<size_t>(r)] = estimator.estimate(body);
    });
    if (stored) {
      store::Transaction tx(writer);
      for (std::size_t r = 0; r < rows; ++r) store::save_fit_pose(writer, fit_ids_[static_cast<size_t>(todo[at + r])], rig, poses[r]);
      tx.commit();
    } else {
      for (std::size_t r = 0; r < rows; ++r) held_poses_[static_cast<size_t>(todo[at + r])] = poses[r];
    }
    for (std::size_t r = 0; r < rows; ++r) shown.tick();
  }
  shown.finish();
  return static_cast<int>(todo.size());
}

void MemberBodies::read(Eigen::Index first, Eigen::Index rows, body::BodyMatrix& out) const {
  decode(first, rows, out);
  if (!unposed_) return;
  if (!poses_ready_) throw_internal("MemberBodies::read: prepare_poses was not called");
  const body::BodyRig& rig = template_.require_rig();
  const Eigen::Index n = template_.rest_positions.rows();
  // The block's poses in two statements (not two a body).
  std::vector<std::optional<body::BodyPose>> poses =
      held_poses_.empty() ? store::load_fit_poses(db_, fit_ids_.data() + first, static_cast<std::size_t>(rows), rig)
                          : std::vector<std::optional<body::BodyPose>>(held_poses_.begin() + first, held_poses_.begin() + first + rows);
  for (const auto& p : poses)
    if (!p) throw_internal("MemberBodies::read: a member has no pose");
  parallel_for(rows, 0, [&](std::int64_t r, int) {
    auto row = out.row(r);
    const mesh::Points body = Eigen::Map<const mesh::Points>(row.data(), n, 3);
    Eigen::Map<mesh::Points>(row.data(), n, 3) = match::unpose(rig, body, *poses[static_cast<size_t>(r)], template_.rest_positions);
  });
}

}  // namespace bodyspace::app
