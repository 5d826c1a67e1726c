#include "store/models.h"

#include <atomic>
#include <cctype>
#include <mutex>
#include <nlohmann/json.hpp>

#include "common/errors.h"
#include "common/parallel.h"
#include "store/body_rows.h"
#include "store/model_codec.h"

namespace bodyspace::store {

namespace {
// A feature names a column: letters, digits and '_' only, checked before any SQL is made of it.
void require_column_name(const std::string& column) {
  bool ok = !column.empty();
  for (char ch : column) ok = ok && (std::isalnum(static_cast<unsigned char>(ch)) || ch == '_');
  if (!ok) throw_usage("feature '" + column + "' is not a column name");
}
}  // namespace

std::string feature_sql(const Connection& db, const std::string& column, const std::string& alias) {
  require_column_name(column);
  const bool is_column =
      db.scalar("SELECT count(*) FROM pragma_table_info('subjects') WHERE name = '" + column + "'") > 0;
  return is_column ? alias + "." + column : "json_extract(" + alias + ".attributes, '$." + column + "')";
}

Selection read_selection(const Connection& db, const std::vector<std::int64_t>& fit_ids,
                         const std::vector<std::string>& features) {
  if (fit_ids.empty()) throw_usage("the selection holds no bodies");
  // The ids are bound as one JSON array: no text of the caller's becomes SQL here.
  std::string sql = "SELECT f.id, s.external_id, f.template_id";
  for (const auto& name : features) {
    // A stored measurement of the fit (stature_m, waist_girth_m, ...), or a subject's column.
    const std::string column = body::feature_column(name);
    require_column_name(column);
    const bool measured = db.scalar("SELECT count(*) FROM pragma_table_info('fit_measurements') WHERE name = '" + column +
                                    "' AND name NOT IN ('fit_id', 'measured_at')") > 0;
    sql += ", " + (measured ? "m." + column : feature_sql(db, column, "s"));
  }
  sql += " FROM json_each(?) j JOIN fits f ON f.id = j.value JOIN subjects s ON s.id = f.subject_id"
         " LEFT JOIN fit_measurements m ON m.fit_id = f.id ORDER BY j.key";
  Statement st = db.prepare(sql);
  st.bind(1, nlohmann::json(fit_ids).dump());
  Selection out;
  std::vector<Eigen::RowVectorXd> feats;
  std::vector<std::string> missing;
  while (st.step()) {
    const std::int64_t fit = st.int64(0), tmpl = st.int64(2);
    if (out.fit_ids.empty())
      out.template_id = tmpl;
    else if (tmpl != out.template_id)
      throw_usage("the selection spans several templates; choose bodies of one");
    out.fit_ids.push_back(fit);
    out.subjects.push_back(st.text(1));
    Eigen::RowVectorXd f(static_cast<Eigen::Index>(features.size()));
    for (size_t j = 0; j < features.size(); ++j) {
      const int col = 3 + static_cast<int>(j);
      if (st.is_null(col)) {
        missing.push_back(st.text(1) + " (" + features[j] + ")");
        f(static_cast<Eigen::Index>(j)) = 0;
      } else {
        f(static_cast<Eigen::Index>(j)) = body::feature_value(features[j], st.real(col));
      }
    }
    feats.push_back(f);
  }
  if (out.fit_ids.size() != fit_ids.size())
    throw Error(ErrorKind::database, db.path().string() + ": " + std::to_string(fit_ids.size() - out.fit_ids.size()) +
                                         " of the selected fits are not in the database");
  if (!missing.empty()) {
    std::string list;
    for (size_t i = 0; i < missing.size() && i < 10; ++i) list += (i ? ", " : "") + missing[i];
    if (missing.size() > 10) list += ", and " + std::to_string(missing.size() - 10) + " more";
    throw_usage("features missing for " + std::to_string(missing.size()) + " row(s): " + list);
  }
  const auto rows = static_cast<Eigen::Index>(out.fit_ids.size());
  out.features.resize(rows, static_cast<Eigen::Index>(features.size()));
  // With no features the matrix has no storage: a row of it would be an offset from a null
  // pointer (undefined behaviour, found by UBSan).
  if (!features.empty())
    for (Eigen::Index i = 0; i < rows; ++i) out.features.row(i) = feats[static_cast<size_t>(i)];
  return out;
}

std::int64_t save_model(Connection& db, StoredModel& m) {
  nlohmann::json features = nlohmann::json::object();
  if (m.features) {
    nlohmann::json map = nlohmann::json::array();
    for (Eigen::Index i = 0; i < m.features->map.rows(); ++i) {
      nlohmann::json row = nlohmann::json::array();
      for (Eigen::Index j = 0; j < m.features->map.cols(); ++j) row.push_back(m.features->map(i, j));
      map.push_back(row);
    }
    nlohmann::json residual = nlohmann::json::array();
    for (Eigen::Index i = 0; i < m.features->residual_covariance.rows(); ++i) {
      nlohmann::json row = nlohmann::json::array();
      for (Eigen::Index j = 0; j < m.features->residual_covariance.cols(); ++j)
        row.push_back(m.features->residual_covariance(i, j));
      residual.push_back(row);
    }
    features = {{"names", m.features->names},
                {"map", map},
                {"residual_covariance", residual},
                {"r2", std::vector<double>(m.features->r2.data(), m.features->r2.data() + m.features->r2.size())},
                {"weights_r2", m.features->weights_r2}};
  }
  if (model_exists(db, m.name))
    throw Error(ErrorKind::database, db.path().string() + ": a model named '" + m.name + "' exists (drop it first)");
  Statement st = db.prepare(
      "INSERT INTO models (name, template_id, selection, options, members, data, features, component_count, "
      "member_count) "
      "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?)");
  st.bind(1, m.name)
      .bind(2, m.template_id)
      .bind(3, m.selection)
      .bind(4, m.options_json)
      .bind(5, nlohmann::json(m.members).dump());
  st.bind_blob(6, encode_model(m.model)).bind(7, features.dump());
  st.bind(8, static_cast<std::int64_t>(m.model.component_count())).bind(9, static_cast<std::int64_t>(m.members.size()));
  st.run("storing model '" + m.name + "'");
  m.id = db.last_insert_id();
  return m.id;
}

StoredModel load_model(const Connection& db, const std::string& name) {
  Statement st = db.prepare(
      "SELECT id, template_id, selection, members, data, features, created_at, options FROM models WHERE name = ?");
  st.bind(1, name);
  if (!st.step()) throw_usage(db.path().string() + ": no model named '" + name + "' (bodyspace model list shows them)");
  StoredModel m;
  m.id = st.int64(0);
  m.name = name;
  m.template_id = st.int64(1);
  m.selection = st.text(2);
  m.created_at = st.text(6);
  m.options_json = st.text(7);
  const std::string what = db.path().string() + ": model '" + name + "'";
  m.model = decode_model(st.blob(4), what);
  try {
    m.members = nlohmann::json::parse(st.text(3)).get<std::vector<std::int64_t>>();
    const auto f = nlohmann::json::parse(st.text(5));
    if (f.contains("map")) {
      body::FeatureMap fm;
      fm.names = f.at("names").get<std::vector<std::string>>();
      const auto& map = f.at("map");
      fm.map.resize(static_cast<Eigen::Index>(map.size()), static_cast<Eigen::Index>(fm.names.size() + 1));
      for (size_t i = 0; i < map.size(); ++i)
        for (size_t j = 0; j < map[i].size(); ++j)
          fm.map(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = map[i][j].get<double>();
      const auto r2 = f.at("r2").get<std::vector<double>>();
      fm.r2 = Eigen::Map<const Eigen::VectorXd>(r2.data(), static_cast<Eigen::Index>(r2.size()));
      fm.weights_r2 = f.value("weights_r2", 0.0);
      if (f.contains("residual_covariance")) {
        const auto& rc = f.at("residual_covariance");
        const auto k = static_cast<Eigen::Index>(rc.size());
        fm.residual_covariance.resize(k, k);
        for (Eigen::Index i = 0; i < k; ++i) {
          if (static_cast<Eigen::Index>(rc[static_cast<size_t>(i)].size()) != k)
            throw std::runtime_error("residual_covariance is not square");
          for (Eigen::Index j = 0; j < k; ++j)
            fm.residual_covariance(i, j) = rc[static_cast<size_t>(i)][static_cast<size_t>(j)].get<double>();
        }
      }
      m.features = fm;
    }
  } catch (const std::exception& e) {
    throw Error(ErrorKind::database, what + ": malformed members or features: " + e.what());
  }
  return m;
}

std::vector<ModelSummary> list_models(const Connection& db) {
  Statement st = db.prepare(
      "SELECT name, selection, created_at, component_count, member_count, length(data) FROM models ORDER BY name");
  std::vector<ModelSummary> out;
  while (st.step()) out.push_back({st.text(0), st.text(1), st.text(2), st.int64(3), st.int64(4), st.int64(5)});
  return out;
}

bool model_exists(const Connection& db, const std::string& name) {
  Statement st = db.prepare("SELECT 1 FROM models WHERE name = ?");
  st.bind(1, name);
  return st.step();
}

void drop_model(Connection& db, const std::string& name) {
  Statement st = db.prepare("DELETE FROM models WHERE name = ?");
  st.bind(1, name);
  st.run("dropping model '" + name + "'");
  if (db.changes() == 0) throw_usage(db.path().string() + ": no model named '" + name + "'");
}

}  // namespace bodyspace::store
