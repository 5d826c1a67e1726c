// The catalogue: typed reads and writes of templates, subjects, scans and fits. Callers
// own the transactions (one subject at a time on import).
#pragma once
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "body/landmarks.h"
#include "common/hash.h"
#include "body/rig.h"
#include "mesh/mesh.h"
#include "store/body_codec.h"
#include "store/sqlite.h"

namespace bodyspace::store {

struct TemplateRecord {
  std::int64_t id = 0;
  std::string name;
  mesh::Points rest_positions;
  mesh::Triangles triangles;
  mesh::Uvs uvs;  ///< empty or one per vertex
  std::vector<body::Landmark> landmarks;
  std::vector<int> poor_region;
  std::string connectivity_hash;  ///< filled by the store
  std::optional<body::BodyRig> rig;  ///< the articulated rig (absent for templates stored before migration 0003)

  /// \throw Error(usage) naming the template when it has no rig (a database made before
  /// rigs: an import with the MakeHuman data stores it).
  const body::BodyRig& require_rig() const;
};

struct SubjectRecord {
  std::int64_t id = 0;
  std::string external_id;
  char sex = 'F';
  double age_years = 0, height_m = 0, weight_kg = 0;
  std::optional<std::string> ethnicity;
  std::string attributes_json = "{}";  ///< a JSON object
};

struct ScanRecord {
  std::int64_t id = 0;
  std::int64_t subject_id = 0;
  std::string source_path, source_hash;
  std::int64_t source_bytes = 0, vertex_count = 0, triangle_count = 0;
  std::string markers_json = "[]";
};

struct FitRecord {
  std::int64_t id = 0;
  std::int64_t subject_id = 0, template_id = 0;
  std::optional<std::int64_t> scan_id;
  std::string method = "imported";
  std::string metrics_json = "{}";
};

/// The id of the template of that name, inserting it when absent (and storing its rig when the
/// stored one has none).
/// \throw Error(database) when a template of that name exists with other triangles.
std::int64_t ensure_template(Connection& db, TemplateRecord& t);
/// \throw Error(database) naming the id when there is none.
TemplateRecord load_template(const Connection& db, std::int64_t id);
/// Ids of every template.
std::vector<std::int64_t> template_ids(const Connection& db);

std::optional<std::int64_t> find_subject(const Connection& db, const std::string& external_id);
/// Whether the subject has at least one fit.
bool subject_has_fit(const Connection& db, std::int64_t subject_id);
/// \throw Error(database) naming the subject and the rule when a CHECK constraint refuses it.
std::int64_t insert_subject(Connection& db, const SubjectRecord& s);
std::int64_t insert_scan(Connection& db, const ScanRecord& s);
/// Encodes `positions` with the template's codec and inserts the fit. Returns its id.
std::int64_t insert_fit(Connection& db, const FitRecord& f, const BodyCodec& codec, const mesh::Points& positions,
                        const CodecOptions& options = {});
/// The same for a body encoded already (by the template's codec; encoding on many cores).
std::int64_t insert_encoded_fit(Connection& db, const FitRecord& f, const EncodedBody& encoded);

/// A body of the template as a mesh: these positions with its triangles and UVs.
mesh::Mesh template_mesh(const TemplateRecord& t, mesh::Points positions);

/// Decoders per template, built on first use (a template's codec needs its triangles).
class CodecCache {
 public:
  explicit CodecCache(const Connection& db) : db_(db) {}
  const BodyCodec& codec(std::int64_t template_id);
  const TemplateRecord& template_record(std::int64_t template_id);

 private:
  const Connection& db_;
  std::map<std::int64_t, std::pair<TemplateRecord, std::unique_ptr<BodyCodec>>> cache_;
};

/// How every message names a stored fit: "fit 12 of subject 'S0003'" (the subject's external id).
std::string fit_label(std::int64_t fit_id, const std::string& subject);

/// A fit's positions (template vertex order, metres).
/// \throw Error(database) naming the fit when there is none or its blob is corrupt.
mesh::Points load_fit_positions(const Connection& db, CodecCache& codecs, std::int64_t fit_id);

}  // namespace bodyspace::store
