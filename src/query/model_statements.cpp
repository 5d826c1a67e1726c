// CREATE MODEL and DROP MODEL: a selection's bodies to a PCA model with a feature map, in
// one transaction on a connection of its own; the selection itself runs read-only.
#include <cmath>

#include "app/model_building.h"
#include "model/features.h"
#include "model/pca.h"
#include "model/shape_model.h"
#include "query/session_impl.h"
#include "store/body_rows.h"
#include "store/models.h"

namespace bodyspace::query {
namespace {

// The statement as the application layer's model spec.
app::ModelSpec spec_of(const CreateModel& c) {
  app::ModelSpec spec;
  spec.name = c.name;
  spec.selection = c.select_text;
  spec.components = c.components;
  spec.variance = c.variance;
  spec.pose = c.unposed ? app::ModelSpec::Pose::unposed : app::ModelSpec::Pose::as_fitted;
  spec.pca_method = c.pca_method;
  spec.oversampling = c.oversampling;
  spec.power_iterations = c.power_iterations;
  spec.seed = c.seed;
  for (const auto& f : c.features) spec.features.push_back(f.text);
  spec.if_exists = c.or_replace      ? app::ModelSpec::IfExists::replace
                   : c.if_not_exists ? app::ModelSpec::IfExists::keep
                                     : app::ModelSpec::IfExists::fail;
  return spec;
}

}  // namespace

SqlText Session::Impl::member_query(const CreateModel& c, const Source& src, std::size_t at, bool& has_fit_id) {
  // The selection alone first: it must give a mesh column (and, from bodies, fit_id).
  Stmt inner = prepare(c.select, src, at);
  const auto cols = column_names(inner.handle());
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

namespace {

// CREATE MODEL, planned: the members' query compiled, whether the name is taken.
class CreateModelPlan : public SessionPlan {
 public:
  CreateModelPlan(Session::Impl& s, const CreateModel& c, const Source& src, std::size_t at)
      : SessionPlan(s, src, at),
        c_(c),
        members_(s.member_query(c, src, at, has_fit_id_)),
        exists_(s.model_exists(c.name)) {}

  std::vector<std::string> describe() const override {
    std::vector<std::string> rows = {"read the members: " + c_.select_text};
    for (auto& r : s_.query_plan(members_, src_, at_)) rows.push_back(std::move(r));
    const app::ModelSpec spec = spec_of(c_);
    if (spec.pose == app::ModelSpec::Pose::unposed)
      rows.push_back("unpose each body to the template's rest pose (its stored pose, or one estimated now by the articulated solver)");
    else
      rows.push_back("bodies as fitted (poses left in)");
    rows.push_back("PCA of their bodies: " + spec.pca_description() + "; " +
                   model::describe_pca_method(spec.pca_method, spec.pca_options()));
    if (!c_.features.empty()) {
      std::string list;
      for (const auto& f : c_.features) list += (list.empty() ? "" : ", ") + f.text;
      rows.push_back("feature map: PCA weights from (" + list + ") by least squares");
    }
    rows.push_back(exists_ ? (c_.or_replace      ? "replace the model '" + c_.name + "' in one transaction"
                              : c_.if_not_exists ? "nothing: a model '" + c_.name + "' exists"
                                                 : "fail: a model '" + c_.name + "' exists")
                           : "store the model '" + c_.name + "' in one transaction");
    return rows;
  }

  void execute(ResultSink& sink) override { s_.create_model(c_, src_, at_, members_, has_fit_id_, exists_, sink); }

 private:
  const CreateModel& c_;
  bool has_fit_id_ = false;
  SqlText members_;
  bool exists_;
};

// DROP MODEL, planned: whether there is such a model (none, without IF EXISTS, is an error now).
class DropModelPlan : public Plan {
 public:
  DropModelPlan(Session::Impl& s, const DropModel& d, const Source& src)
      : s_(s), d_(d), exists_(s.model_exists(d.name)) {
    if (!exists_ && !d.if_exists) {
      std::string names;
      for (const auto& m : store::list_models(s.db)) names += (names.empty() ? "" : ", ") + m.name;
      throw_at(src, d.name_at, "no model named '" + d.name + "'" + (names.empty() ? "" : " (models: " + names + ")"));
    }
  }

  std::vector<std::string> describe() const override {
    return {exists_ ? "delete the model '" + d_.name + "' in one transaction"
                    : "nothing: there is no model '" + d_.name + "'"};
  }

  void execute(ResultSink& sink) override {
    if (exists_) {
      store::Connection writer = store::open_database(s_.db.path(), true);
      store::Transaction tx(writer);
      store::drop_model(writer, d_.name);
      tx.commit();
      s_.context.forget_models();
    }
    emit(sink, {"model", "dropped"}, {{d_.name, std::int64_t{exists_ ? 1 : 0}}});
  }

 private:
  Session::Impl& s_;
  const DropModel& d_;
  bool exists_;
};

}  // namespace

std::unique_ptr<Plan> plan_create_model(Session::Impl& s, const CreateModel& c, const Source& src, std::size_t at) {
  return std::make_unique<CreateModelPlan>(s, c, src, at);
}

std::unique_ptr<Plan> plan_drop_model(Session::Impl& s, const DropModel& d, const Source& src) {
  return std::make_unique<DropModelPlan>(s, d, src);
}

void Session::Impl::create_model(const CreateModel& c, const Source& src, std::size_t at, const SqlText& members,
                                 bool has_fit_id, bool exists, ResultSink& sink) {
  if (exists && c.if_not_exists) return emit(sink, {"model", "created"}, {{c.name, std::int64_t{0}}});
  if (exists && !c.or_replace)
    throw_at(src, c.name_at,
             "a model named '" + c.name + "' exists (CREATE OR REPLACE MODEL replaces it; DROP MODEL removes it)");
  Stmt st = prepare(members, src, at);
  std::vector<std::string> meshes;
  std::vector<char> raw;  // per row: raw positions rather than a stored fit (from its header)
  app::ModelMembers input;
  std::vector<double> features;
  const int f = static_cast<int>(c.features.size());
  std::int64_t vertices = 0;
  while (step(st.handle(), src, at)) {
    const std::size_t row = meshes.size() + 1;
    if (sqlite3_column_type(st.handle(), 0) != SQLITE_BLOB)
      throw_at(src, c.select.source_begin(), "CREATE MODEL: row " + std::to_string(row) + " has no mesh");
    const std::string_view v(static_cast<const char*>(sqlite3_column_blob(st.handle(), 0)),
                             static_cast<std::size_t>(sqlite3_column_bytes(st.handle(), 0)));
    const MeshHeader h = read_mesh_header(v, "CREATE MODEL: the mesh of row " + std::to_string(row));
    if (meshes.empty()) {
      input.template_id = h.template_id;
      vertices = context.template_record(h.template_id).rest_positions.rows();
    } else if (h.template_id != input.template_id) {
      throw_at(src, c.select.source_begin(), "CREATE MODEL: the rows span several templates; choose bodies of one");
    }
    if (h.vertex_count != static_cast<std::uint32_t>(vertices))
      throw_at(src, c.select.source_begin(),
               "CREATE MODEL: the mesh of row " + std::to_string(row) + " has the wrong number of vertices");
    meshes.emplace_back(v);
    raw.push_back(static_cast<char>(h.encoding == MeshEncoding::positions));
    if (has_fit_id) input.fit_ids.push_back(sqlite3_column_int64(st.handle(), 1));
    for (int j = 0; j < f; ++j) {
      if (sqlite3_column_type(st.handle(), 2 + j) == SQLITE_NULL)
        throw_at(src, c.features[static_cast<std::size_t>(j)].sql.source_begin(),
                 "CREATE MODEL: the feature " + c.features[static_cast<std::size_t>(j)].text + " is NULL in row " +
                     std::to_string(row));
      features.push_back(sqlite3_column_double(st.handle(), 2 + j));
    }
  }
  st.finalize();  // the read is over: release its lock before anything is written
  if (meshes.size() < 2)
    throw_at(src, c.select.source_begin(),
             "CREATE MODEL: the query gives " + std::to_string(meshes.size()) + " bodies; a model needs at least 2");
  // The bodies are held as their payloads (the codec's 20-odd KB, not 320 KB of coordinates)
  // and decoded block by block as the PCA reads them.
  input.payloads.reserve(meshes.size());
  for (const std::string& mesh : meshes) input.payloads.emplace_back(mesh_payload(mesh));
  input.raw = std::move(raw);
  meshes.clear();
  meshes.shrink_to_fit();
  const auto count = input.count();
  input.features = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      features.data(), count, f);
  app::BuiltModel built;
  {
    store::Connection writer = store::open_database(db.path(), true);
    try {
      built = app::build_model(writer, spec_of(c), std::move(input));
    } catch (const Error& e) {
      if (e.kind() != ErrorKind::usage) throw;
      throw_at(src, c.name_at, std::string("CREATE MODEL: ") + e.what());
    }
  }
  context.forget_models();
  emit(sink, {"model", "bodies", "components", "variance_explained"},
       {{c.name, static_cast<std::int64_t>(count), static_cast<std::int64_t>(built.components),
         std::round(built.variance_explained * 1e4) / 1e4}});
}

}  // namespace bodyspace::query
