// A model's members as a model::BodySource: each read decodes a block of bodies on every core
// and, for a model of unposed bodies, unposes each by its pose. Nothing but the block is held,
// so a PCA of 100,000 stored fits reads them from the database pass by pass.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "match/body_pose.h"
#include "model/body_source.h"
#include "store/body_codec.h"
#include "store/catalogue.h"
#include "store/sqlite.h"

namespace bodyspace::app {

class MemberBodies : public model::BodySource {
 public:
  /// Stored fits, read by id from `db` at each read (`db` must outlive the source).
  MemberBodies(const store::Connection& db, std::int64_t template_id, std::vector<std::int64_t> fit_ids, bool unposed);
  /// Bodies a query gave, held as mesh payloads (the codec's bytes, or raw float64 positions
  /// where raw[i]); fit_ids, when one a body, name the fits whose stored poses unpose them.
  MemberBodies(const store::Connection& db, std::int64_t template_id, std::vector<std::string> payloads, std::vector<char> raw,
               std::vector<std::int64_t> fit_ids, bool unposed);

  /// For unposed members: estimates the pose of each member that has none stored, and stores
  /// those of stored fits on `writer` (one transaction a block), so that the next model need not
  /// estimate them again. Returns how many were estimated. Call before the first read.
  /// `progress`: on a terminal.
  int prepare_poses(store::Connection& writer, bool progress = false);

  Eigen::Index count() const override;
  Eigen::Index dimension() const override { return 3 * static_cast<Eigen::Index>(template_.rest_positions.rows()); }
  void read(Eigen::Index first, Eigen::Index rows, body::BodyMatrix& out) const override;

  const store::TemplateRecord& template_record() const { return template_; }

 private:
  // The bodies of [first, first + rows) as stored or given (not unposed).
  void decode(Eigen::Index first, Eigen::Index rows, body::BodyMatrix& out) const;
  // What a member is called in errors: "DB: fit 12 (subject S0003)" or "the mesh of row 4".
  std::string what(Eigen::Index i, const std::string& subject) const;

  const store::Connection& db_;
  store::TemplateRecord template_;
  store::BodyCodec codec_;
  std::vector<std::int64_t> fit_ids_;
  std::vector<std::string> payloads_;  // empty: read the fits by id
  std::vector<char> raw_;
  bool unposed_ = false;
  bool poses_ready_ = false;
  std::vector<std::optional<body::BodyPose>> held_poses_;  // for bodies that are not stored fits
};

}  // namespace bodyspace::app
