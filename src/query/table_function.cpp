#include "query/table_function.h"

#include <cstdio>
#include <cstring>

#include <sqlite3.h>

#include "common/errors.h"
#include "query/mesh_value.h"

namespace bodyspace::query {
namespace {

struct Table : sqlite3_vtab {
  TableFunction* function = nullptr;
  int visible = 0;  // output columns; the parameters follow as hidden columns
};

struct Cursor : sqlite3_vtab_cursor {
  std::unique_ptr<RowSource> rows;
  sqlite3_int64 rowid = 0;
  bool eof = true;
};

int fail(sqlite3_vtab* vtab, const std::string& message) {
  sqlite3_free(vtab->zErrMsg);
  vtab->zErrMsg = sqlite3_mprintf("%s", message.c_str());
  return SQLITE_ERROR;
}

int connect(sqlite3* db, void* aux, int, const char* const*, sqlite3_vtab** out, char** error) {
  auto* f = static_cast<TableFunction*>(aux);
  std::string decl = "CREATE TABLE x(";
  const auto cols = f->columns();
  for (const auto& c : cols) decl += c + ", ";
  const auto params = f->parameters();
  for (std::size_t i = 0; i < params.size(); ++i) decl += "\"_" + params[i] + "\" HIDDEN" + (i + 1 < params.size() ? ", " : "");
  // One more hidden column takes the named arguments, after any number of positional ones.
  decl += ", \"_named\" HIDDEN)";
  const int rc = sqlite3_declare_vtab(db, decl.c_str());
  if (rc != SQLITE_OK) {
    *error = sqlite3_mprintf("%s: %s", f->name().c_str(), sqlite3_errmsg(db));
    return rc;
  }
  auto* t = new Table();
  t->function = f;
  t->visible = static_cast<int>(cols.size());
  *out = t;
  return SQLITE_OK;
}

int disconnect(sqlite3_vtab* vtab) {
  delete static_cast<Table*>(vtab);
  return SQLITE_OK;
}

int best_index(sqlite3_vtab* vtab, sqlite3_index_info* info) {
  auto* t = static_cast<Table*>(vtab);
  const int params = static_cast<int>(t->function->parameters().size()) + 1;
  std::vector<int> constraint_of(static_cast<std::size_t>(params), -1);
  for (int i = 0; i < info->nConstraint; ++i) {
    const auto& c = info->aConstraint[i];
    const int p = c.iColumn - t->visible;
    if (p < 0 || c.op != SQLITE_INDEX_CONSTRAINT_EQ) continue;
    // An argument that depends on a table not yet joined: ask for another join order.
    if (!c.usable) return SQLITE_CONSTRAINT;
    constraint_of[static_cast<std::size_t>(p)] = i;
  }
  // Arguments fill the hidden columns in order (the named ones, if any, in the column after
  // the last positional one).
  int given = 0;
  while (given < params && constraint_of[static_cast<std::size_t>(given)] >= 0) ++given;
  for (int p = 0; p < given; ++p) {
    info->aConstraintUsage[constraint_of[static_cast<std::size_t>(p)]].argvIndex = p + 1;
    info->aConstraintUsage[constraint_of[static_cast<std::size_t>(p)]].omit = 1;
  }
  if (static_cast<std::size_t>(given) < t->function->required())
    return fail(vtab, t->function->name() + "() needs at least " + std::to_string(t->function->required()) + " arguments, " +
                          std::to_string(given) + " given: " + t->function->signature());
  info->idxNum = given;
  // A call makes its rows (a fit, synthesis, an edit): costly to run, and few rows. So SQLite
  // puts it outside a join, run once, rather than inside, run again for every row of the
  // other side (`FROM bodies b, fit_scan(...)` fitted the scan once per body).
  info->estimatedCost = 1e6;
  info->estimatedRows = 10;
  return SQLITE_OK;
}

int open_cursor(sqlite3_vtab*, sqlite3_vtab_cursor** out) {
  *out = new Cursor();
  return SQLITE_OK;
}

int close_cursor(sqlite3_vtab_cursor* c) {
  delete static_cast<Cursor*>(c);
  return SQLITE_OK;
}

int advance(Cursor* c) {
  try {
    c->eof = !c->rows->next();
    ++c->rowid;
    return SQLITE_OK;
  } catch (const std::exception& e) {
    c->eof = true;
    return fail(c->pVtab, e.what());
  }
}

int filter(sqlite3_vtab_cursor* cur, int, const char*, int argc, sqlite3_value** argv) {
  auto* c = static_cast<Cursor*>(cur);
  auto* t = static_cast<Table*>(cur->pVtab);
  try {
    std::vector<SqlValue> values;
    values.reserve(static_cast<size_t>(argc));
    for (int i = 0; i < argc; ++i) values.push_back(SqlValue::from(argv[i]));
    Arguments args = split_arguments(std::move(values));
    // Parameters may also be named (synthesize('m', 10, seed => 3)), in their order.
    const auto params = t->function->parameters();
    for (std::size_t i = 0; i < params.size(); ++i) {
      const auto it = args.named.find(params[i]);
      if (it == args.named.end()) continue;
      if (i < args.positional.size()) throw_usage(t->function->name() + "(): " + params[i] + " is given twice");
      if (i > args.positional.size()) throw_usage(t->function->name() + "(): " + params[i] + " is named, but the arguments before it are missing");
      args.positional.push_back(it->second);
      args.named.erase(it);
    }
    if (args.positional.size() > t->function->parameters().size() || args.positional.size() < t->function->required())
      throw_usage(t->function->name() + "() was given " + std::to_string(args.positional.size()) +
                  " positional arguments: " + t->function->signature());
    c->rows = t->function->open(args);
    c->rowid = 0;
  } catch (const std::exception& e) {
    c->eof = true;
    return fail(cur->pVtab, e.what());
  }
  return advance(c);
}

int next(sqlite3_vtab_cursor* cur) { return advance(static_cast<Cursor*>(cur)); }
int eof(sqlite3_vtab_cursor* cur) { return static_cast<Cursor*>(cur)->eof ? 1 : 0; }

int column(sqlite3_vtab_cursor* cur, sqlite3_context* ctx, int i) {
  auto* c = static_cast<Cursor*>(cur);
  auto* t = static_cast<Table*>(cur->pVtab);
  if (i >= t->visible) {
    sqlite3_result_null(ctx);
    return SQLITE_OK;
  }
  try {
    c->rows->column(ctx, i);
  } catch (const std::exception& e) {
    sqlite3_result_error(ctx, e.what(), -1);
  }
  return SQLITE_OK;
}

int rowid(sqlite3_vtab_cursor* cur, sqlite3_int64* out) {
  *out = static_cast<Cursor*>(cur)->rowid;
  return SQLITE_OK;
}

sqlite3_module make_module() {
  sqlite3_module m;
  std::memset(&m, 0, sizeof m);
  m.iVersion = 0;
  m.xCreate = nullptr;  // eponymous only: it cannot be CREATEd as a table
  m.xConnect = connect;
  m.xBestIndex = best_index;
  m.xDisconnect = disconnect;
  m.xDestroy = disconnect;
  m.xOpen = open_cursor;
  m.xClose = close_cursor;
  m.xFilter = filter;
  m.xNext = next;
  m.xEof = eof;
  m.xColumn = column;
  m.xRowid = rowid;
  return m;
}

}  // namespace

std::string TableFunction::signature() const {
  std::string s = name() + "(";
  const auto p = parameters();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (i == required()) s += " [";
    s += (i ? ", " : "") + p[i];
  }
  if (p.size() > required()) s += "]";
  return s + " [, name => value ...])";
}

void register_table_function(sqlite3* db, TableFunction& f) {
  static const sqlite3_module module = make_module();
  const std::string name = f.name();
  if (sqlite3_create_module_v2(db, name.c_str(), &module, &f, nullptr) != SQLITE_OK)
    throw_internal("registering " + name + ": " + sqlite3_errmsg(db));
}

void result_mesh(sqlite3_context* ctx, std::int64_t template_id, const double* xyz, std::size_t vertex_count) {
  const std::size_t bytes = positions_value_bytes(vertex_count);
  char* out = static_cast<char*>(sqlite3_malloc64(bytes));
  if (!out) {
    sqlite3_result_error_nomem(ctx);
    return;
  }
  write_positions_value(template_id, xyz, vertex_count, out);
  sqlite3_result_blob64(ctx, out, bytes, sqlite3_free);
}

void result_text(sqlite3_context* ctx, const std::string& text) {
  sqlite3_result_text64(ctx, text.data(), text.size(), SQLITE_TRANSIENT, SQLITE_UTF8);
}

std::string json_numbers(const double* values, std::size_t count) {
  std::string out = "[";
  char buf[32];
  for (std::size_t i = 0; i < count; ++i) {
    std::snprintf(buf, sizeof buf, "%.6g", values[i]);
    out += (i ? "," : "") + std::string(buf);
  }
  return out + "]";
}

}  // namespace bodyspace::query
