#include "query/functions.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <vector>

#include <sqlite3.h>

#include "app/sizing.h"
#include "body/measurements.h"
#include "common/errors.h"
#include "common/table.h"
#include "mesh/geometry.h"
#include "query/body_context.h"
#include "query/sql_values.h"

namespace bodyspace::query {
namespace {

// One call of a function: its arguments read with errors that name function and argument.
class Call {
 public:
  Call(const char* name, sqlite3_context* c, int argc, sqlite3_value** argv) : name_(name), c_(c), argc_(argc), argv_(argv) {}
  BodyContext& context() const { return *static_cast<BodyContext*>(sqlite3_user_data(c_)); }
  bool is_null(int i) const { return sqlite3_value_type(argv_[i]) == SQLITE_NULL; }
  bool any_null() const {
    for (int i = 0; i < argc_; ++i)
      if (is_null(i)) return true;
    return false;
  }
  std::string arg_name(int i) const { return std::string(name_) + "(): argument " + std::to_string(i + 1); }

  std::string_view mesh(int i) const {
    if (sqlite3_value_type(argv_[i]) != SQLITE_BLOB) throw_usage(arg_name(i) + " must be a mesh, not " + type_name(argv_[i]));
    const std::string_view b(static_cast<const char*>(sqlite3_value_blob(argv_[i])), static_cast<std::size_t>(sqlite3_value_bytes(argv_[i])));
    if (!is_mesh_value(b)) throw_usage(arg_name(i) + " must be a mesh, not " + type_name(argv_[i]));
    return b;
  }
  const mesh::Points& positions(int i, MeshHeader* h = nullptr) const { return context().positions(mesh(i), arg_name(i), h); }
  double number(int i) const {
    const int t = sqlite3_value_type(argv_[i]);
    if (t != SQLITE_INTEGER && t != SQLITE_FLOAT) throw_usage(arg_name(i) + " must be a number, not " + type_name(argv_[i]));
    return sqlite3_value_double(argv_[i]);
  }
  std::string text(int i) const {
    if (sqlite3_value_type(argv_[i]) != SQLITE_TEXT) throw_usage(arg_name(i) + " must be text, not " + type_name(argv_[i]));
    return reinterpret_cast<const char*>(sqlite3_value_text(argv_[i]));
  }
  const store::TemplateRecord& template_of(int i) const {
    MeshHeader h = read_mesh_header(mesh(i), arg_name(i));
    return context().template_record(h.template_id);
  }
  std::int64_t template_id(int i) const { return read_mesh_header(mesh(i), arg_name(i)).template_id; }

  void result(double v) const { sqlite3_result_double(c_, v); }
  void result_integer(std::int64_t v) const { sqlite3_result_int64(c_, v); }
  void result_mesh(std::int64_t template_id, const mesh::Points& p) const {
    const std::size_t n = static_cast<std::size_t>(p.rows()), bytes = positions_value_bytes(n);
    char* out = static_cast<char*>(sqlite3_malloc64(bytes));
    if (!out) {
      sqlite3_result_error_nomem(c_);
      return;
    }
    write_positions_value(template_id, p.data(), n, out);
    sqlite3_result_blob64(c_, out, bytes, sqlite3_free);
  }

 private:
  const char* name_;
  sqlite3_context* c_;
  int argc_;
  sqlite3_value** argv_;
};

using Body = std::function<void(const Call&)>;

// Runs a function body, turning exceptions into SQLite errors (they must not cross C).
void guarded(sqlite3_context* c, const Call& call, const Body& body) {
  try {
    body(call);
  } catch (const std::exception& e) {
    sqlite3_result_error(c, e.what(), -1);
  }
}

struct Registration {
  const char* name;
  int args;
  bool null_in_null_out;
  Body body;
};

// The measurement named by argument 2, on the mesh of argument 1; a failure names the fit.
double measured(const Call& c) {
  const std::string name = c.text(1);
  const auto& m = c.context().measurer(c.template_id(0));
  anthropometry::find_definition(m.definitions(), name);  // an unknown name before any decoding
  const auto& p = c.positions(0);
  try {
    return m.measure(p, name);
  } catch (const Error& e) {
    if (e.kind() != ErrorKind::data) throw;
    throw Error(ErrorKind::data, c.arg_name(0) + c.context().stored_fit_named(c.mesh(0)) + ": " + e.message());
  }
}

const std::vector<Registration>& registrations() {
  static const std::vector<Registration> all = {
      {"stature", 1, true,
       [](const Call& c) {
         const auto& p = c.positions(0);
         c.result(p.col(1).maxCoeff() - p.col(1).minCoeff());
       }},
      {"surface_area", 1, true,
       [](const Call& c) {
         const auto& t = c.template_of(0);
         c.result(mesh::surface_area(c.positions(0), t.triangles));
       }},
      {"volume", 1, true,
       [](const Call& c) {
         const auto& t = c.template_of(0);
         const auto& loops = c.context().boundary_loops(c.template_id(0));
         c.result(mesh::enclosed_volume(c.positions(0), t.triangles, loops));
       }},
      {"weight_estimate", 1, true,
       [](const Call& c) {
         const auto& t = c.template_of(0);
         const auto& p = c.positions(0);
         c.result(body::mosteller_weight_kg(mesh::surface_area(p, t.triangles), p.col(1).maxCoeff() - p.col(1).minCoeff()));
       }},
      // measure(mesh, 'waist_girth'): one of the measurement set; circumference() is the name
      // of the first girths, kept (its 'waist', 'hip', ... are the set's aliases).
      {"measure", 2, true, [](const Call& c) { c.result(measured(c)); }},
      {"circumference", 2, true, [](const Call& c) { c.result(measured(c)); }},
      {"distance", 2, true,
       [](const Call& c) {
         if (c.template_id(0) != c.template_id(1)) throw_usage("distance(): the two meshes belong to different templates");
         const mesh::Points a = c.positions(0);  // NOLINT(performance-unnecessary-copy-initialization): positions(1) reuses the buffer
         const auto& b = c.positions(1);
         c.result(1000 * (a - b).rowwise().norm().mean());
       }},
      {"morph", 3, true,
       [](const Call& c) {
         const double t = c.number(2);
         if (c.template_id(0) != c.template_id(1)) throw_usage("morph(): the two meshes belong to different templates");
         const mesh::Points a = c.positions(0);  // NOLINT(performance-unnecessary-copy-initialization): positions(1) reuses the buffer
         const auto& b = c.positions(1);
         c.result_mesh(c.template_id(0), (1 - t) * a + t * b);
       }},
      {"pca_weight", 3, true,
       [](const Call& c) {
         const std::string name = c.text(1);
         const double index = c.number(2);
         const store::StoredModel& m = c.context().model(name);
         const int k = m.model.component_count();
         if (index != std::floor(index) || index < 1 || index > k)
           throw_usage("pca_weight(): component " + std::to_string(index) + " is outside 1.." + std::to_string(k) + " of model '" + name + "'");
         if (c.template_id(0) != m.template_id) throw_usage("pca_weight(): the mesh is not of model '" + name + "''s template");
         const auto i = static_cast<Eigen::Index>(index) - 1;
         const Eigen::VectorXd& w = c.context().model_weights(name, c.template_id(0), c.positions(0));
         c.result(w(i) / std::sqrt(m.model.variances(i)));
       }},
      {"vertex_count", 1, true,
       [](const Call& c) { c.result_integer(read_mesh_header(c.mesh(0), c.arg_name(0)).vertex_count); }},
      {"cbrt", 1, true, [](const Call& c) { c.result(std::cbrt(c.number(0))); }},
  };
  return all;
}

void dispatch(sqlite3_context* ctx, int argc, sqlite3_value** argv, const Registration& r) {
  const Call call(r.name, ctx, argc, argv);
  if (r.null_in_null_out && call.any_null()) {
    sqlite3_result_null(ctx);
    return;
  }
  guarded(ctx, call, r.body);
}

template <std::size_t I>
void trampoline(sqlite3_context* ctx, int argc, sqlite3_value** argv) {
  dispatch(ctx, argc, argv, registrations()[I]);
}

template <std::size_t... I>
void register_all(sqlite3* db, BodyContext& context, std::index_sequence<I...>) {
  (sqlite3_create_function_v2(db, registrations()[I].name, registrations()[I].args, SQLITE_UTF8 | SQLITE_DETERMINISTIC, &context,
                              &trampoline<I>, nullptr, nullptr, nullptr),
   ...);
}

void named_args(sqlite3_context* ctx, int argc, sqlite3_value** argv) {
  try {
    std::vector<std::pair<std::string, SqlValue>> args;
    for (int i = 0; i + 1 < argc; i += 2) args.emplace_back(reinterpret_cast<const char*>(sqlite3_value_text(argv[i])), SqlValue::from(argv[i + 1]));
    const std::string bytes = encode_named_arguments(args);
    sqlite3_result_blob64(ctx, bytes.data(), bytes.size(), SQLITE_TRANSIENT);
  } catch (const std::exception& e) {
    sqlite3_result_error(ctx, e.what(), -1);
  }
}

// mean_mesh(mesh): the average body of a group, vertex by vertex.
struct MeanState {
  mesh::Points* sum;
  std::int64_t template_id;
  std::int64_t count;
};

void mean_step(sqlite3_context* ctx, int, sqlite3_value** argv) {
  if (sqlite3_value_type(argv[0]) == SQLITE_NULL) return;
  auto* s = static_cast<MeanState*>(sqlite3_aggregate_context(ctx, sizeof(MeanState)));
  if (!s) {
    sqlite3_result_error_nomem(ctx);
    return;
  }
  const Call call("mean_mesh", ctx, 1, argv);
  guarded(ctx, call, [&](const Call& c) {
    MeshHeader h;
    const auto& p = c.positions(0, &h);
    if (!s->sum) {
      s->sum = new mesh::Points(mesh::Points::Zero(p.rows(), 3));
      s->template_id = h.template_id;
    }
    if (h.template_id != s->template_id) throw_usage("mean_mesh(): the meshes belong to different templates");
    *s->sum += p;
    ++s->count;
  });
}

void mean_final(sqlite3_context* ctx) {
  auto* s = static_cast<MeanState*>(sqlite3_aggregate_context(ctx, 0));
  if (!s || !s->sum) {
    sqlite3_result_null(ctx);
    return;
  }
  const Call call("mean_mesh", ctx, 0, nullptr);
  call.result_mesh(s->template_id, *s->sum / static_cast<double>(s->count));
  delete s->sum;
  s->sum = nullptr;
}

// percentile(x, p): the p-th percentile (0..100) of a group's values, linearly interpolated
// between the nearest ranks (as a sizing survey reports P5, P50, P95); NULLs are left out.
struct PercentileState {
  std::vector<double>* values;
  double p;
};

void percentile_step(sqlite3_context* ctx, int, sqlite3_value** argv) {
  auto* s = static_cast<PercentileState*>(sqlite3_aggregate_context(ctx, sizeof(PercentileState)));
  if (!s) {
    sqlite3_result_error_nomem(ctx);
    return;
  }
  const Call call("percentile", ctx, 2, argv);
  guarded(ctx, call, [&](const Call& c) {
    const double p = c.number(1);
    if (!(p >= 0 && p <= 100)) throw_usage("percentile(): argument 2 must be a percentage from 0 to 100, not " + fixed(p, 1));
    if (!s->values) s->values = new std::vector<double>(), s->p = p;
    if (p != s->p) throw_usage("percentile(): argument 2 must be the same for the whole group");
    if (!c.is_null(0)) s->values->push_back(c.number(0));
  });
}

void percentile_final(sqlite3_context* ctx) {
  auto* s = static_cast<PercentileState*>(sqlite3_aggregate_context(ctx, 0));
  if (!s || !s->values || s->values->empty()) {
    sqlite3_result_null(ctx);
    if (s) delete s->values, s->values = nullptr;
    return;
  }
  sqlite3_result_double(ctx, app::percentile_of(*s->values, s->p));
  delete s->values;
  s->values = nullptr;
}

}  // namespace

void register_functions(sqlite3* db, BodyContext& context) {
  constexpr std::size_t kCount = 11;
  if (registrations().size() != kCount) throw_internal("register_functions: the list and the count differ");
  register_all(db, context, std::make_index_sequence<kCount>{});
  sqlite3_create_function_v2(db, "_named_args", -1, SQLITE_UTF8 | SQLITE_DETERMINISTIC, nullptr, &named_args, nullptr, nullptr, nullptr);
  sqlite3_create_function_v2(db, "mean_mesh", 1, SQLITE_UTF8, &context, nullptr, &mean_step, &mean_final, nullptr);
  sqlite3_create_function_v2(db, "percentile", 2, SQLITE_UTF8 | SQLITE_DETERMINISTIC, &context, nullptr, &percentile_step, &percentile_final,
                             nullptr);
}

}  // namespace bodyspace::query
