#include "query/body_context.h"

#include <cstring>

#include "app/model_actions.h"
#include "common/hash.h"
#include "common/errors.h"
#include "mesh/topology.h"

namespace bodyspace::query {

const mesh::Points& BodyContext::positions(std::string_view value, const std::string& what, MeshHeader* header) {
  const MeshHeader h = read_mesh_header(value, what);
  if (header) *header = h;
  const store::TemplateRecord& t = template_record(h.template_id);
  if (static_cast<Eigen::Index>(h.vertex_count) != t.rest_positions.rows())
    throw_usage(what + " has " + std::to_string(h.vertex_count) + " vertices; its template '" + t.name + "' has " +
                std::to_string(t.rest_positions.rows()));
  const std::string_view payload = mesh_payload(value);
  if (h.encoding == MeshEncoding::positions) {
    scratch_.resize(h.vertex_count, 3);
    std::memcpy(scratch_.data(), payload.data(), payload.size());
    return scratch_;
  }
  std::string key = stored_body_key(h.template_id, payload);
  for (const auto& d : decoded_)
    if (d.key == key) return d.positions;
  Decoded& slot = decoded_[next_slot_];
  next_slot_ = (next_slot_ + 1) % decoded_.size();
  slot.key.clear();
  if (ahead_.take(key, slot.positions)) {
    slot.key = std::move(key);
    return slot.positions;
  }
  try {
    codec(h.template_id).decode(payload, slot.positions, what);
  } catch (const Error& e) {
    if (e.kind() != ErrorKind::database) throw;
    throw Error(ErrorKind::database, std::string(e.what()) + stored_fit_named(payload));
  }
  slot.key = std::move(key);
  return slot.positions;
}

std::string BodyContext::stored_body_key(std::int64_t template_id, std::string_view payload) {
  // The codec's header (the first 32 bytes) holds the grid and a checksum of the body.
  std::string key = std::to_string(template_id) + ":" + std::to_string(payload.size()) + ":";
  key.append(payload.substr(0, std::min<std::size_t>(32, payload.size())));
  return key;
}

std::string BodyContext::stored_fit_named(std::string_view payload) const {
  // Only when a body does not decode: which stored fit holds these bytes (the damaged blob
  // itself, read from the database), so that its owner can be found. The length is compared
  // first, which SQLite reads from the record without the blob.
  try {
    store::Statement st = db_.prepare(
        "SELECT f.id, s.external_id FROM fits f JOIN subjects s ON s.id = f.subject_id WHERE length(f.positions) = ? AND f.positions = ? LIMIT 1");
    st.bind(1, static_cast<std::int64_t>(payload.size())).bind_blob(2, payload);
    if (st.step()) return " (" + store::fit_label(st.int64(0), st.text(1)) + ")";
  } catch (const Error&) {
    // Naming the fit is a courtesy; the error itself stands.
  }
  return "";
}

const std::vector<std::vector<int>>& BodyContext::boundary_loops(std::int64_t template_id) {
  auto it = loops_.find(template_id);
  if (it == loops_.end()) {
    const auto& t = template_record(template_id);
    it = loops_.emplace(template_id, mesh::boundary_loops(t.triangles, static_cast<int>(t.rest_positions.rows()))).first;
  }
  return it->second;
}

const anthropometry::Measurer& BodyContext::measurer(std::int64_t template_id) {
  auto it = measurers_.find(template_id);
  if (it == measurers_.end()) {
    const auto& t = template_record(template_id);
    const int expected = transfer::default_joint_regressor().vertex_count;
    if (t.rest_positions.rows() != expected)
      throw_usage("template " + std::to_string(t.id) + " ('" + t.name + "') has " + std::to_string(t.rest_positions.rows()) +
                  " vertices: the measurement set is defined on the MakeHuman template's topology (" + std::to_string(expected) +
                  " vertices)");
    it = measurers_.emplace(template_id, std::make_unique<anthropometry::Measurer>(anthropometry::makehuman_measurer(t.triangles, t.landmarks))).first;
  }
  return *it->second;
}

const Eigen::VectorXd& BodyContext::model_weights(const std::string& name, std::int64_t template_id, const mesh::Points& body) {
  const std::string hash = fnv1a64_hex(
      std::string_view(reinterpret_cast<const char*>(body.data()), static_cast<std::size_t>(body.size()) * sizeof(double)));
  const auto key = std::make_pair(name, hash);
  if (auto it = weights_.find(key); it != weights_.end()) return it->second;
  if (weights_.size() >= 256) weights_.clear();  // a bound, not a policy: queries repeat the last few bodies
  return weights_[key] = app::model_weights(template_record(template_id), model(name), body);
}

const store::StoredModel& BodyContext::model(const std::string& name) {
  auto it = models_.find(name);
  if (it != models_.end()) return *it->second;
  store::Statement exists = db_.prepare("SELECT count(*) FROM models WHERE name = ?");
  exists.bind(1, name);
  exists.step();
  if (exists.int64(0) == 0) {
    std::string names;
    for (const auto& s : store::list_models(db_)) names += (names.empty() ? "" : ", ") + s.name;
    throw_usage("no model named '" + name + "' (" + (names.empty() ? "the database has none; CREATE MODEL makes one" : "models: " + names) + ")");
  }
  auto m = std::make_unique<store::StoredModel>(store::load_model(db_, name));
  return *models_.emplace(name, std::move(m)).first->second;
}

}  // namespace bodyspace::query
