#include "query/connection_install.h"

#include <sqlite3.h>

#include <memory>
#include <vector>

#include "common/errors.h"
#include "query/bodies_table.h"
#include "query/body_context.h"
#include "query/functions.h"
#include "query/measurement_tables.h"
#include "query/model_tables.h"
#include "query/table_function.h"
#include "store/database.h"

namespace bodyspace::query {
namespace {

// What one connection's functions share, alive as long as the connection.
struct Installed {
  store::Connection db;
  BodyContext context;
  std::vector<std::unique_ptr<TableFunction>> tables;
  explicit Installed(sqlite3* h) : db(store::Connection::borrow(h)), context(db) {}
};

void bodyspace_version(sqlite3_context* ctx, int, sqlite3_value**) { sqlite3_result_text(ctx, BODYSPACE_VERSION, -1, SQLITE_STATIC); }

}  // namespace

std::vector<std::unique_ptr<TableFunction>> register_body_sql(sqlite3* db, BodyContext& context, bool with_bodies) {
  register_functions(db, context);
  std::vector<std::unique_ptr<TableFunction>> tables = make_model_tables(context);
  tables.push_back(make_measurements_table(context));
  for (auto& t : tables) register_table_function(db, *t);
  if (with_bodies) create_bodies_table(db, context);
  return tables;
}

void install_on_connection(sqlite3* h) {
  auto state = std::make_unique<Installed>(h);
  const std::string file = state->db.path().empty() ? "the database" : state->db.path().string();
  // A bodyspace file of another schema would answer with wrong columns: say what to do.
  const bool bodyspace_file = state->db.scalar("SELECT count(*) FROM main.sqlite_schema WHERE name IN ('fits', 'subjects')") == 2;
  if (bodyspace_file) {
    const std::int64_t v = state->db.scalar("PRAGMA main.user_version");
    if (v != store::schema_version())
      throw Error(ErrorKind::database, file + ": schema version " + std::to_string(v) + ", where this bodyspace reads " +
                                           std::to_string(store::schema_version()) + " (`bodyspace db migrate " + file +
                                           "` brings an older file up to date)");
  }
  // First the function whose destructor frees the rest: SQLite calls it when the connection
  // closes (or at once, when the registration fails), so that whatever is registered after it
  // never outlives what it points to, even when a later step fails.
  Installed* kept = state.release();
  if (sqlite3_create_function_v2(h, "bodyspace_version", 0, SQLITE_UTF8 | SQLITE_DETERMINISTIC, kept, &bodyspace_version, nullptr,
                                 nullptr, [](void* p) { delete static_cast<Installed*>(p); }) != SQLITE_OK)
    throw Error(ErrorKind::database, file + ": registering bodyspace's functions: " + sqlite3_errmsg(h));
  kept->tables = register_body_sql(h, kept->context, bodyspace_file);
}

bool is_linked_sqlite(int (*libversion_number)()) { return libversion_number == &sqlite3_libversion_number; }

}  // namespace bodyspace::query
