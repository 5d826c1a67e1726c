// CREATE MODEL and DROP MODEL: a selection's bodies to a PCA model with a feature map, in
// one transaction on a connection of its own; the selection itself runs read-only.
#include <atomic>
#include <cmath>
#include <mutex>
#include <nlohmann/json.hpp>

#include "common/parallel.h"
#include "model/features.h"
#include "model/shape_model.h"
#include "query/session_impl.h"
#include "store/models.h"

namespace bodyspace::query {
namespace {

// Decodes the collected mesh values into rows of one matrix, on every core.
void decode_rows(BodyContext& context, const std::vector<std::string>& values, std::int64_t template_id,
                 model::BodyMatrix& out) {
  const store::TemplateRecord& t = context.template_record(template_id);
  const auto n = t.rest_positions.rows();
  out.resize(static_cast<Eigen::Index>(values.size()), 3 * n);
  // The session's codec, built (once) here on this thread; decoding with it is const.
  const store::BodyCodec& codec = context.codec(template_id);
  std::vector<mesh::Points> scratch(
      static_cast<size_t>(parallel_workers(static_cast<std::int64_t>(values.size()), 0, 50)));
  parallel_for(
      static_cast<std::int64_t>(values.size()), 0,
      [&](std::int64_t item, int worker) {
        const auto i = static_cast<std::size_t>(item);
        mesh::Points& p = scratch[static_cast<size_t>(worker)];
        const std::string what = "CREATE MODEL: the mesh of row " + std::to_string(i + 1);
        const MeshHeader h = read_mesh_header(values[i], what);
        if (h.template_id != template_id)
          throw_usage("CREATE MODEL: row " + std::to_string(i + 1) + " is of another template");
        if (h.vertex_count != static_cast<std::uint32_t>(n)) throw_usage(what + " has the wrong number of vertices");
        auto row = out.row(static_cast<Eigen::Index>(i));
        if (h.encoding == MeshEncoding::positions) {
          std::memcpy(row.data(), mesh_payload(values[i]).data(), static_cast<std::size_t>(24 * n));
        } else {
          codec.decode(mesh_payload(values[i]), p, what);
          row = Eigen::Map<const Eigen::RowVectorXd>(p.data(), 3 * n);
        }
      },
      /*min_items_per_worker=*/50);
}

std::string pca_description(const CreateModel& c) {
  if (c.components) return std::to_string(*c.components) + " components";
  return "the fewest components that keep " + fixed(100 * c.variance.value_or(0.95), 1) + " % of the variance";
}

}  // namespace

SqlText Session::Impl::member_query(const CreateModel& c, const Source& src, std::size_t at, bool& has_fit_id) {
  // The selection alone first: it must give a mesh column (and, from bodies, fit_id).
  Stmt inner = prepare(c.select, src, at);
  const auto cols = column_names(inner.get());
  const bool has_mesh = std::find(cols.begin(), cols.end(), "mesh") != cols.end();
  has_fit_id = std::find(cols.begin(), cols.end(), "fit_id") != cols.end();
  if (!has_mesh)
    throw_at(src, c.select.source_begin(),
             "CREATE MODEL: the query gives no mesh column (SELECT * FROM bodies ... gives one)");
  SqlText w;
  w.append(std::string("SELECT mesh, ") + (has_fit_id ? "fit_id" : "NULL"), at, false);
  for (const auto& f : c.features) {
    w.append(", (", f.sql.source_begin(), false);
    w.append(f.sql);
    w.append(")", f.sql.source_begin(), false);
  }
  w.append(" FROM (", c.select.source_begin(), false);
  w.append(c.select);
  w.append(")", c.select.source_begin(), false);
  return w;
}

void Session::Impl::create_model(const CreateModel& c, const Source& src, std::size_t at, ResultSink& sink,
                                 bool explain_only) {
  bool has_fit_id = false;
  const SqlText members = member_query(c, src, at, has_fit_id);
  const bool exists = model_exists(c.name);
  if (explain_only) {
    std::vector<std::vector<std::string>> rows = {{"read the members: " + c.select_text}};
    for (auto& r : query_plan(members, src, at)) rows.push_back(std::move(r));
    rows.push_back({"PCA of their bodies: " + pca_description(c) + " (Gram matrix by BLAS, eigenpairs by Spectra)"});
    if (!c.features.empty()) {
      std::string list;
      for (const auto& f : c.features) list += (list.empty() ? "" : ", ") + f.text;
      rows.push_back({"feature map: PCA weights from (" + list + ") by least squares"});
    }
    rows.push_back({exists ? (c.or_replace      ? "replace the model '" + c.name + "' in one transaction"
                              : c.if_not_exists ? "nothing: a model '" + c.name + "' exists"
                                                : "fail: a model '" + c.name + "' exists")
                           : "store the model '" + c.name + "' in one transaction"});
    return emit_plan(sink, rows);
  }
  if (exists && c.if_not_exists) return emit(sink, {"model", "created"}, {{c.name, std::int64_t{0}}});
  if (exists && !c.or_replace)
    throw_at(src, c.name_at,
             "a model named '" + c.name + "' exists (CREATE OR REPLACE MODEL replaces it; DROP MODEL removes it)");
  Stmt st = prepare(members, src, at);
  std::vector<std::string> meshes;
  std::vector<std::int64_t> fit_ids;
  std::vector<double> features;
  std::int64_t template_id = 0;
  const int f = static_cast<int>(c.features.size());
  while (step(st.get(), src, at)) {
    const std::size_t row = meshes.size() + 1;
    if (sqlite3_column_type(st.get(), 0) != SQLITE_BLOB)
      throw_at(src, c.select.source_begin(), "CREATE MODEL: row " + std::to_string(row) + " has no mesh");
    const std::string_view v(static_cast<const char*>(sqlite3_column_blob(st.get(), 0)),
                             static_cast<std::size_t>(sqlite3_column_bytes(st.get(), 0)));
    const MeshHeader h = read_mesh_header(v, "CREATE MODEL: the mesh of row " + std::to_string(row));
    if (meshes.empty())
      template_id = h.template_id;
    else if (h.template_id != template_id)
      throw_at(src, c.select.source_begin(), "CREATE MODEL: the rows span several templates; choose bodies of one");
    meshes.emplace_back(v);
    if (has_fit_id) fit_ids.push_back(sqlite3_column_int64(st.get(), 1));
    for (int j = 0; j < f; ++j) {
      if (sqlite3_column_type(st.get(), 2 + j) == SQLITE_NULL)
        throw_at(src, c.features[static_cast<std::size_t>(j)].sql.source_begin(),
                 "CREATE MODEL: the feature " + c.features[static_cast<std::size_t>(j)].text + " is NULL in row " +
                     std::to_string(row));
      features.push_back(sqlite3_column_double(st.get(), 2 + j));
    }
  }
  st.reset();
  if (meshes.size() < 2)
    throw_at(src, c.select.source_begin(),
             "CREATE MODEL: the query gives " + std::to_string(meshes.size()) + " bodies; a model needs at least 2");
  model::BodyMatrix bodies;
  decode_rows(context, meshes, template_id, bodies);
  meshes.clear();
  meshes.shrink_to_fit();
  model::PcaOptions o;
  if (c.components) o.components = *c.components;
  if (c.variance) o.variance_fraction = *c.variance;
  store::StoredModel m;
  m.name = c.name;
  m.selection = c.select_text;
  m.template_id = template_id;
  m.members = fit_ids;
  Eigen::MatrixXd weights;
  const auto count = bodies.rows();
  try {
    m.model = model::build_model_in_place(bodies, o, &weights);
    if (f > 0) {
      const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> F(features.data(),
                                                                                                       count, f);
      std::vector<std::string> names;
      for (const auto& feature : c.features) names.push_back(feature.text);
      m.features = model::fit_feature_map(weights, F, names);
    }
  } catch (const Error& e) {
    throw_at(src, c.name_at, std::string("CREATE MODEL: ") + e.what());
  }
  nlohmann::json how = nlohmann::json::object();
  if (c.components) how["components"] = *c.components;
  if (c.variance) how["variance"] = *c.variance;
  how["features"] = nlohmann::json::array();
  for (const auto& feature : c.features) how["features"].push_back(feature.text);
  m.options_json = how.dump();
  {
    store::Connection writer = store::open_database(db.path(), true);
    store::Transaction tx(writer);
    store::Statement del = writer.prepare("DELETE FROM models WHERE name = ?");
    del.bind(1, c.name);
    del.run("replacing model '" + c.name + "'");
    store::save_model(writer, m);
    tx.commit();
  }
  context.forget_models();
  const double explained = m.model.total_variance > 0 ? m.model.variances.sum() / m.model.total_variance : 1;
  emit(sink, {"model", "bodies", "components", "variance_explained"},
       {{c.name, static_cast<std::int64_t>(count), static_cast<std::int64_t>(m.model.component_count()),
         std::round(explained * 1e4) / 1e4}});
}

void Session::Impl::drop_model(const DropModel& d, const Source& src, ResultSink& sink, bool explain_only) {
  const bool exists = model_exists(d.name);
  if (!exists && !d.if_exists) {
    std::string names;
    for (const auto& s : store::list_models(db)) names += (names.empty() ? "" : ", ") + s.name;
    throw_at(src, d.name_at, "no model named '" + d.name + "'" + (names.empty() ? "" : " (models: " + names + ")"));
  }
  if (explain_only)
    return emit_plan(sink, {{exists ? "delete the model '" + d.name + "' in one transaction"
                                    : "nothing: there is no model '" + d.name + "'"}});
  if (exists) {
    store::Connection writer = store::open_database(db.path(), true);
    store::Transaction tx(writer);
    store::drop_model(writer, d.name);
    tx.commit();
    context.forget_models();
  }
  emit(sink, {"model", "dropped"}, {{d.name, std::int64_t{exists ? 1 : 0}}});
}

}  // namespace bodyspace::query
