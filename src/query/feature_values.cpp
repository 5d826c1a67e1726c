#include "query/feature_values.h"

#include <algorithm>

#include "common/errors.h"
#include "model/features.h"
#include "query/body_context.h"
#include "query/functions.h"
#include "query/parser.h"
#include "store/database.h"

namespace bodyspace::query {
namespace {

const body::FeatureMap& map_of(const store::StoredModel& m, const std::string& function) {
  if (!m.features)
    throw_usage(function + "(): model '" + m.name + "' has no features (CREATE MODEL ... OPTIONS (features = (height_m, ...)))");
  return *m.features;
}

std::string feature_list(const body::FeatureMap& f) {
  std::string list;
  for (const auto& n : f.names) list += (list.empty() ? "" : ", ") + body::feature_expression(n);
  return list;
}

std::string select_features(const body::FeatureMap& f) {
  std::string sql = "SELECT ";
  for (std::size_t i = 0; i < f.names.size(); ++i) sql += (i ? ", (" : "(") + body::feature_expression(f.names[i]) + ")";
  return sql;
}

Eigen::VectorXd read_row(store::Statement& st, const store::StoredModel& m, const std::string& function) {
  const auto& f = *m.features;
  if (!st.step()) throw_internal("features: no row");
  Eigen::VectorXd out(static_cast<Eigen::Index>(f.names.size()));
  for (std::size_t i = 0; i < f.names.size(); ++i) {
    if (st.is_null(static_cast<int>(i)))
      throw_usage(function + "(): the feature " + body::feature_expression(f.names[i]) + " of model '" + m.name + "' is NULL here");
    out(static_cast<Eigen::Index>(i)) = st.real(static_cast<int>(i));
  }
  return out;
}

// SQLite's "no such column: x" becomes a message that says what to give.
[[noreturn]] void explain_failure(const Error& e, const store::StoredModel& m, const std::string& function) {
  const std::string what = e.what();
  const auto at = what.find("no such column: ");
  if (at == std::string::npos) throw;
  std::string column = what.substr(at + 16);
  column = column.substr(0, column.find_first_of(" \n("));
  throw_usage(function + "(): model '" + m.name + "' has the features " + feature_list(*m.features) + "; give " + column + " => ...");
}

}  // namespace

Eigen::VectorXd features_at(const store::Connection& db, const store::StoredModel& m, const std::map<std::string, double>& columns,
                            const std::string& function) {
  const auto& f = map_of(m, function);
  if (columns.empty()) throw_internal("features_at: no columns");
  std::string sql = select_features(f) + " FROM (SELECT ";
  int i = 0;
  for (const auto& [name, value] : columns) {
    ++i;
    sql += (i > 1 ? ", ?" : "?") + std::to_string(i) + " AS " + sql_identifier(name);
  }
  sql += ")";
  try {
    store::Statement st = db.prepare(sql);
    i = 0;
    for (const auto& [name, value] : columns) st.bind(++i, value);
    return read_row(st, m, function);
  } catch (const Error& e) {
    if (e.kind() != ErrorKind::database) throw;
    explain_failure(e, m, function);
  }
}

FeatureChange features_changed(const store::Connection& db, const store::StoredModel& m, const std::string& subject,
                               const std::map<std::string, double>& changes, const std::string& function) {
  map_of(m, function);
  std::vector<std::string> columns;
  {
    store::Statement st = db.prepare("SELECT name FROM pragma_table_info('bodies', 'main')");
    while (st.step()) columns.push_back(st.text(0));
  }
  for (const auto& [name, change] : changes)
    if (std::find(columns.begin(), columns.end(), name) == columns.end())
      throw_usage(function + "(): '" + name + "' is not a column of bodies (height_m, weight_kg, age_years, ...)");
  store::Statement known = db.prepare("SELECT count(*) FROM main.bodies WHERE subject = ?");
  known.bind(1, subject);
  known.step();
  if (known.int64(0) == 0) throw_usage(function + "(): no subject '" + subject + "' with a body");
  auto evaluate = [&](bool changed) {
    std::string sql = select_features(*m.features) + " FROM (SELECT ";
    int p = 1;
    for (std::size_t i = 0; i < columns.size(); ++i) {
      const std::string c = sql_identifier(columns[i]);
      sql += i ? ", " : "";
      if (changed && changes.count(columns[i])) sql += "(" + c + " + ?" + std::to_string(++p) + ") AS " + c;
      else sql += c;
    }
    sql += " FROM main.bodies WHERE subject = ?1)";
    try {
      store::Statement st = db.prepare(sql);
      st.bind(1, subject);
      p = 1;
      if (changed)
        for (const auto& c : columns)
          if (const auto it = changes.find(c); it != changes.end()) st.bind(++p, it->second);
      return read_row(st, m, function);
    } catch (const Error& e) {
      if (e.kind() != ErrorKind::database) throw;
      explain_failure(e, m, function);
    }
  };
  return {evaluate(false), evaluate(true)};
}

Eigen::MatrixXd features_of_people(const std::filesystem::path& database, const store::StoredModel& m, const app::People& people) {
  if (!m.features)
    throw_usage("model '" + m.name + "' has no features to condition on (build it with features, e.g. height_m, cbrt(weight_kg))");
  const body::FeatureMap& f = *m.features;
  const store::Connection db = store::open_database(database, false);
  BodyContext context(db);
  register_functions(db.handle(), context);
  // The columns are names of letters, digits and '_' (read_people_csv), the values are bound.
  std::string sql = select_features(f) + " FROM (SELECT ";
  for (std::size_t c = 0; c < people.columns.size(); ++c) sql += (c ? ", ?" : "?") + std::to_string(c + 1) + " AS " + people.columns[c];
  sql += ")";
  std::optional<store::Statement> st;
  try {
    st.emplace(db.prepare(sql));
  } catch (const Error& e) {
    if (e.kind() != ErrorKind::database) throw;
    throw_usage(people.path.string() + ": model '" + m.name + "' has the features " + feature_list(f) +
                "; the file's columns cannot give them (" + e.what() + ")");
  }
  Eigen::MatrixXd out(static_cast<Eigen::Index>(people.rows.size()), static_cast<Eigen::Index>(f.names.size()));
  for (std::size_t r = 0; r < people.rows.size(); ++r) {
    const app::People::Row& p = people.rows[r];
    st->reset();
    for (std::size_t c = 0; c < p.fields.size(); ++c) {
      const auto v = app::number_field(p.fields[c]);
      if (v) st->bind(static_cast<int>(c + 1), *v);
      else st->bind(static_cast<int>(c + 1), p.fields[c]);
    }
    if (!st->step()) throw_internal("features_of_people: no row");
    for (std::size_t j = 0; j < f.names.size(); ++j) {
      if (st->is_null(static_cast<int>(j)))
        throw_input(people.path.string() + ":" + std::to_string(p.line) + ": the feature " + body::feature_expression(f.names[j]) +
                    " of model '" + m.name + "' is NULL here");
      out(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(j)) = st->real(static_cast<int>(j));
    }
  }
  return out;
}

}  // namespace bodyspace::query
