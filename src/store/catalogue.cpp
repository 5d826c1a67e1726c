#include "store/catalogue.h"

#include <cstdio>
#include <cstring>

#include <nlohmann/json.hpp>

#include "common/errors.h"
#include "store/rig_codec.h"

namespace bodyspace::store {
namespace {
template <class Matrix, class Stored>
std::string pack(const Matrix& m) {
  std::string out(static_cast<size_t>(m.size()) * sizeof(Stored), '\0');
  size_t k = 0;
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j, ++k) {
      const Stored v = static_cast<Stored>(m(i, j));
      std::memcpy(out.data() + k * sizeof(Stored), &v, sizeof(Stored));
    }
  return out;
}

template <class Matrix, class Stored>
Matrix unpack(std::string_view bytes, Eigen::Index cols, const std::string& what) {
  if (bytes.size() % (sizeof(Stored) * static_cast<size_t>(cols)) != 0)
    throw Error(ErrorKind::database, what + ": a blob of " + std::to_string(bytes.size()) + " bytes is not a whole number of rows");
  const auto rows = static_cast<Eigen::Index>(bytes.size() / (sizeof(Stored) * static_cast<size_t>(cols)));
  Matrix m(rows, cols);
  size_t k = 0;
  for (Eigen::Index i = 0; i < rows; ++i)
    for (Eigen::Index j = 0; j < cols; ++j, ++k) {
      Stored v;
      std::memcpy(&v, bytes.data() + k * sizeof(Stored), sizeof(Stored));
      m(i, j) = static_cast<typename Matrix::Scalar>(v);
    }
  return m;
}

std::string triangles_hash(const mesh::Triangles& t) { return fnv1a64_hex(pack<mesh::Triangles, std::int32_t>(t)); }
}  // namespace

std::int64_t ensure_template(Connection& db, TemplateRecord& t) {
  t.connectivity_hash = triangles_hash(t.triangles);
  bool stored = false;
  {
    Statement st = db.prepare("SELECT id, connectivity_hash FROM templates WHERE name = ?");
    st.bind(1, t.name);
    if (st.step()) {
      if (st.text(1) != t.connectivity_hash)
        throw Error(ErrorKind::database, db.path().string() + ": template '" + t.name +
                                             "' is stored with other triangles (a different mesh under the same name)");
      t.id = st.int64(0);
      stored = true;
    }
  }
  if (stored) {
    if (t.rig) {
      Statement up = db.prepare("UPDATE templates SET rig = ? WHERE id = ? AND rig IS NULL");
      up.bind_blob(1, store::encode_rig(*t.rig)).bind(2, t.id);
      up.run("storing the rig of template '" + t.name + "'");
    }
    return t.id;
  }
  nlohmann::json landmarks = nlohmann::json::array();
  for (const auto& l : t.landmarks) landmarks.push_back({{"name", l.name}, {"vertex", l.vertex}, {"description", l.description}});
  const nlohmann::json regions = {{"poor", t.poor_region}};
  Statement st = db.prepare(
      "INSERT INTO templates (name, vertex_count, triangle_count, connectivity_hash, triangles, rest_positions, uvs, landmarks, regions, rig) "
      "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  st.bind(1, t.name).bind(2, static_cast<std::int64_t>(t.rest_positions.rows())).bind(3, static_cast<std::int64_t>(t.triangles.rows()));
  st.bind(4, t.connectivity_hash);
  st.bind_blob(5, pack<mesh::Triangles, std::int32_t>(t.triangles));
  st.bind_blob(6, pack<mesh::Points, double>(t.rest_positions));
  if (t.uvs.rows() == t.rest_positions.rows()) st.bind_blob(7, pack<mesh::Uvs, float>(t.uvs));
  else st.bind_null(7);
  st.bind(8, landmarks.dump()).bind(9, regions.dump());
  if (t.rig) st.bind_blob(10, store::encode_rig(*t.rig));
  else st.bind_null(10);
  st.run("storing template '" + t.name + "'");
  t.id = db.last_insert_id();
  return t.id;
}

TemplateRecord load_template(const Connection& db, std::int64_t id) {
  Statement st = db.prepare(
      "SELECT name, vertex_count, triangle_count, connectivity_hash, triangles, rest_positions, uvs, landmarks, regions, rig "
      "FROM templates WHERE id = ?");
  st.bind(1, id);
  const std::string what = db.path().string() + ": template " + std::to_string(id);
  if (!st.step()) throw Error(ErrorKind::database, what + ": no such template");
  TemplateRecord t;
  t.id = id;
  t.name = st.text(0);
  t.connectivity_hash = st.text(3);
  t.triangles = unpack<mesh::Triangles, std::int32_t>(st.blob(4), 3, what);
  t.rest_positions = unpack<mesh::Points, double>(st.blob(5), 3, what);
  if (!st.is_null(6)) t.uvs = unpack<mesh::Uvs, float>(st.blob(6), 2, what);
  if (t.rest_positions.rows() != st.int64(1) || t.triangles.rows() != st.int64(2))
    throw Error(ErrorKind::database, what + ": stored counts disagree with its blobs");
  if (t.triangles.size() && (t.triangles.minCoeff() < 0 || t.triangles.maxCoeff() >= t.rest_positions.rows()))
    throw Error(ErrorKind::database, what + ": a triangle names a vertex outside the template");
  try {
    for (const auto& l : nlohmann::json::parse(st.text(7))) t.landmarks.push_back({l.at("name"), l.at("vertex"), l.value("description", "")});
    t.poor_region = nlohmann::json::parse(st.text(8)).value("poor", std::vector<int>{});
  } catch (const nlohmann::json::exception& e) {
    throw Error(ErrorKind::database, what + ": malformed landmarks or regions: " + e.what());
  }
  if (!st.is_null(9)) {
    try {
      t.rig = store::decode_rig(st.blob(9), what + "'s rig");
    } catch (const Error& e) {
      throw Error(ErrorKind::database, e.message());
    }
    if (t.rig->vertex_count() != t.rest_positions.rows()) throw Error(ErrorKind::database, what + ": its rig is for another vertex count");
  }
  return t;
}

const body::BodyRig& TemplateRecord::require_rig() const {
  if (!rig)
    throw_usage("template '" + name + "' has no rig (the database was made before rigs were stored; an import with the MakeHuman data stores it: "
                "bodyspace import DB MANIFEST)");
  return *rig;
}

std::vector<std::int64_t> template_ids(const Connection& db) {
  Statement st = db.prepare("SELECT id FROM templates ORDER BY id");
  std::vector<std::int64_t> ids;
  while (st.step()) ids.push_back(st.int64(0));
  return ids;
}

std::optional<std::int64_t> find_subject(const Connection& db, const std::string& external_id) {
  Statement st = db.prepare("SELECT id FROM subjects WHERE external_id = ?");
  st.bind(1, external_id);
  if (st.step()) return st.int64(0);
  return std::nullopt;
}

bool subject_has_fit(const Connection& db, std::int64_t subject_id) {
  Statement st = db.prepare("SELECT 1 FROM fits WHERE subject_id = ? LIMIT 1");
  st.bind(1, subject_id);
  return st.step();
}

std::int64_t insert_subject(Connection& db, const SubjectRecord& s) {
  Statement st = db.prepare(
      "INSERT INTO subjects (external_id, sex, age_years, height_m, weight_kg, ethnicity, attributes) VALUES (?, ?, ?, ?, ?, ?, ?)");
  st.bind(1, s.external_id).bind(2, std::string(1, s.sex)).bind(3, s.age_years).bind(4, s.height_m).bind(5, s.weight_kg);
  st.bind(6, s.ethnicity).bind(7, s.attributes_json);
  st.run("storing subject '" + s.external_id + "'");
  return db.last_insert_id();
}

std::int64_t insert_scan(Connection& db, const ScanRecord& s) {
  Statement st = db.prepare(
      "INSERT INTO scans (subject_id, source_path, source_hash, source_bytes, vertex_count, triangle_count, markers) "
      "VALUES (?, ?, ?, ?, ?, ?, ?)");
  st.bind(1, s.subject_id).bind(2, s.source_path).bind(3, s.source_hash).bind(4, s.source_bytes).bind(5, s.vertex_count);
  st.bind(6, s.triangle_count).bind(7, s.markers_json);
  st.run("storing the scan " + s.source_path);
  return db.last_insert_id();
}

std::int64_t insert_fit(Connection& db, const FitRecord& f, const BodyCodec& codec, const mesh::Points& positions,
                        const CodecOptions& options) {
  return insert_encoded_fit(db, f, codec.encode(positions, options));
}

std::int64_t insert_encoded_fit(Connection& db, const FitRecord& f, const EncodedBody& e) {
  Statement st = db.prepare(
      "INSERT INTO fits (subject_id, template_id, scan_id, positions, codec, quantization_bits, max_error_m, method, metrics) "
      "VALUES (?, ?, ?, ?, 'bsd1-template', ?, ?, ?, ?)");
  st.bind(1, f.subject_id).bind(2, f.template_id).bind(3, f.scan_id).bind_blob(4, e.bytes).bind(5, e.quantization_bits);
  st.bind(6, e.max_error_m).bind(7, f.method).bind(8, f.metrics_json);
  st.run("storing a fit of subject " + std::to_string(f.subject_id));
  return db.last_insert_id();
}

mesh::Mesh template_mesh(const TemplateRecord& t, mesh::Points positions) {
  mesh::Mesh m;
  m.positions = std::move(positions);
  m.triangles = t.triangles;
  if (t.uvs.rows() == m.positions.rows()) m.uvs = t.uvs;
  return m;
}

const TemplateRecord& CodecCache::template_record(std::int64_t template_id) {
  codec(template_id);
  return cache_.at(template_id).first;
}

const BodyCodec& CodecCache::codec(std::int64_t template_id) {
  auto it = cache_.find(template_id);
  if (it == cache_.end()) {
    TemplateRecord t = load_template(db_, template_id);
    auto codec = std::make_unique<BodyCodec>(t.rest_positions, t.triangles);
    it = cache_.emplace(template_id, std::make_pair(std::move(t), std::move(codec))).first;
  }
  return *it->second.second;
}

std::string fit_label(std::int64_t fit_id, const std::string& subject) {
  return "fit " + std::to_string(fit_id) + " of subject '" + subject + "'";
}

mesh::Points load_fit_positions(const Connection& db, CodecCache& codecs, std::int64_t fit_id) {
  Statement st = db.prepare("SELECT f.template_id, f.positions, f.codec, s.external_id FROM fits f JOIN subjects s ON s.id = f.subject_id WHERE f.id = ?");
  st.bind(1, fit_id);
  if (!st.step()) throw Error(ErrorKind::database, db.path().string() + ": fit " + std::to_string(fit_id) + ": no such fit");
  const std::string what = db.path().string() + ": " + fit_label(fit_id, st.text(3));
  if (st.text(2) != "bsd1-template") throw Error(ErrorKind::database, what + ": unknown codec '" + st.text(2) + "'");
  return codecs.codec(st.int64(0)).decode(st.blob(1), what);
}

}  // namespace bodyspace::store
