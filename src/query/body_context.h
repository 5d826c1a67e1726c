// What the query functions share on one connection: the templates and their codecs, the
// models (loaded once per statement run), and mesh values turned into positions (a stored
// fit is decoded once even when several functions of a row read it).
#pragma once
#include <array>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>

#include "anthropometry/measurer.h"
#include "mesh/mesh.h"
#include "query/decode_ahead.h"
#include "query/mesh_value.h"
#include "store/catalogue.h"
#include "store/models.h"

namespace bodyspace::query {

class BodyContext {
 public:
  explicit BodyContext(const store::Connection& db, int decode_workers = DecodeAhead::default_workers())
      : db_(db), codecs_(db), ahead_(decode_workers) {}

  /// Where relative file names in statements are found (default: the working folder).
  std::filesystem::path base_dir = ".";
  /// The most bodies one synthesize() call may make.
  std::int64_t max_synthesize = 1000000;
  /// True once the running statement is past its time limit: long work inside a function
  /// (a fit) polls it, since SQLite's own progress handler only runs between VM steps.
  std::function<bool()> cancelled;
  std::filesystem::path resolve(const std::string& file) const {
    const std::filesystem::path p(file);
    return p.is_absolute() ? p : base_dir / p;
  }

  const store::Connection& db() const { return db_; }
  /// \throw Error(database) naming the template when there is none.
  const store::TemplateRecord& template_record(std::int64_t id) { return codecs_.template_record(id); }
  /// The template's body codec (built on first use).
  const store::BodyCodec& codec(std::int64_t template_id) { return codecs_.codec(template_id); }
  /// The session's codecs, for the store's readers (subject_body, ...).
  store::CodecCache& codecs() { return codecs_; }

  /// The template's boundary loops (holes at eyes and mouth, capped by volume()), found once.
  const std::vector<std::vector<int>>& boundary_loops(std::int64_t template_id);

  /// The measurement set's measurer for the template's bodies (built once).
  /// \throw Error(usage) naming the template when it is not of the MakeHuman topology the
  /// set is defined on.
  const anthropometry::Measurer& measurer(std::int64_t template_id);

  /// The positions of a mesh value; `what` names it in errors ("stature(): argument 1").
  /// The reference stays valid until the next call.
  const mesh::Points& positions(std::string_view value, const std::string& what, MeshHeader* header = nullptr);

  /// How a stored fit's body is named in the decoded cache and in DecodeAhead: the template,
  /// the length, and the codec's header (which holds a checksum of the rest).
  static std::string stored_body_key(std::int64_t template_id, std::string_view payload);
  /// Fits queued to be decoded on other cores (by the bodies table), taken by positions().
  DecodeAhead& decode_ahead() { return ahead_; }
  const DecodeAhead& decode_ahead() const { return ahead_; }

  /// \throw Error(usage) naming the model (and those there are) when there is none.
  const store::StoredModel& model(const std::string& name);
  /// Forgets loaded models (after CREATE or DROP MODEL).
  void forget_models() { models_.clear(), weights_.clear(); }
  /// A body's weights in the model (app::model_weights: an unposed model unposes it first),
  /// kept for the last bodies asked, since pca_weight(mesh, m, 1), (mesh, m, 2), ... ask again.
  const Eigen::VectorXd& model_weights(const std::string& model, std::int64_t template_id, const mesh::Points& body);
  /// " (fit 12 of subject 'S3')": the stored fit whose blob these bytes are, or "" (a body
  /// made in the query).
  std::string stored_fit_named(std::string_view payload) const;

 private:
  const store::Connection& db_;
  store::CodecCache codecs_;
  std::map<std::string, std::unique_ptr<store::StoredModel>> models_;
  std::map<std::int64_t, std::vector<std::vector<int>>> loops_;
  std::map<std::int64_t, std::unique_ptr<anthropometry::Measurer>> measurers_;
  std::map<std::pair<std::string, std::string>, Eigen::VectorXd> weights_;  // (model, body hash) -> weights
  // The last stored fits decoded, keyed by their codec header (which holds a checksum).
  struct Decoded {
    std::string key;
    mesh::Points positions;
  };
  std::array<Decoded, 4> decoded_;
  std::size_t next_slot_ = 0;
  mesh::Points scratch_;
  DecodeAhead ahead_;  // last: its workers stop before the codecs they use go
};

}  // namespace bodyspace::query
