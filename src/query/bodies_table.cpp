#include "query/bodies_table.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <memory>
#include <vector>

#include <sqlite3.h>

#include "common/errors.h"
#include "query/body_context.h"
#include "query/decode_ahead.h"
#include "query/mesh_value.h"
#include "store/sqlite.h"

namespace bodyspace::query {
namespace {

struct Table : sqlite3_vtab {
  sqlite3* db = nullptr;
  BodyContext* context = nullptr;
  std::vector<std::string> columns;  // main.bodies' columns, in order; `mesh` follows them
  double rows = 1;                   // an estimate, for the planner
  int mesh_column() const { return static_cast<int>(columns.size()); }
};

// One row read ahead: its values (copies, since the inner statement has moved on) and its fit.
struct Row {
  std::vector<sqlite3_value*> values;  // by inner statement column; the fit's blob not among them
  std::int64_t rowid = 0, template_id = 0;
  std::shared_ptr<const std::string> payload;
  std::string key;  // the fit's name in DecodeAhead
  Row() = default;
  Row(const Row&) = delete;
  Row& operator=(const Row&) = delete;
  Row(Row&& o) noexcept : values(std::move(o.values)), rowid(o.rowid), template_id(o.template_id), payload(std::move(o.payload)), key(std::move(o.key)) {}
  ~Row() {
    for (sqlite3_value* v : values) sqlite3_value_free(v);
  }
};

struct Cursor : sqlite3_vtab_cursor {
  sqlite3_stmt* stmt = nullptr;  // the inner statement over main.bodies
  std::string stmt_sql;          // kept across xFilter calls that plan the same
  std::vector<int> inner_of;     // vtab column -> inner statement column (-1: not read)
  int rowid_column = 0;                           // in the inner statement: the subject's id
  int template_column = -1, payload_column = -1;  // in the inner statement, with the mesh
  bool ahead = false;            // the mesh is read: rows are read ahead, their fits decoded ahead
  bool inner_done = true;
  bool at_row = false;           // streaming: the inner statement is on a row
  std::deque<Row> rows;          // reading ahead: the current row first
  Table* table() const { return static_cast<Table*>(pVtab); }
  std::uintptr_t owner() const { return reinterpret_cast<std::uintptr_t>(this); }
};

int fail(sqlite3_vtab* vtab, const std::string& message, int rc = SQLITE_ERROR) {
  sqlite3_free(vtab->zErrMsg);
  vtab->zErrMsg = sqlite3_mprintf("%s", message.c_str());
  return rc;
}

// The columns of the database's bodies view, and their declared types ("" for none).
bool view_columns(sqlite3* db, std::vector<std::string>& names, std::vector<std::string>* types) {
  sqlite3_stmt* st = nullptr;
  const bool ok = sqlite3_prepare_v2(db, "SELECT * FROM main.bodies LIMIT 0", -1, &st, nullptr) == SQLITE_OK;
  for (int i = 0; ok && i < sqlite3_column_count(st); ++i) {
    names.emplace_back(sqlite3_column_name(st, i));
    const char* type = sqlite3_column_decltype(st, i);
    if (types) types->emplace_back(type ? type : "");
  }
  sqlite3_finalize(st);
  return ok;
}

int connect(sqlite3* db, void* aux, int, const char* const*, sqlite3_vtab** out, char** error) {
  auto t = std::make_unique<Table>();
  t->db = db;
  t->context = static_cast<BodyContext*>(aux);
  std::vector<std::string> types;
  if (!view_columns(db, t->columns, &types)) {
    *error = sqlite3_mprintf("bodies: %s", sqlite3_errmsg(db));
    return SQLITE_ERROR;
  }
  // The view's columns with their declared types, so that comparisons apply the same
  // affinities to the table's columns as to the view's.
  std::string decl = "CREATE TABLE x(";
  for (std::size_t i = 0; i < t->columns.size(); ++i)
    decl += store::sql_identifier(t->columns[i]) + (types[i].empty() ? std::string() : " " + types[i]) + ", ";
  sqlite3_stmt* st = nullptr;
  decl += "mesh BLOB)";
  if (sqlite3_prepare_v2(db, "SELECT max(rowid) FROM main.subjects", -1, &st, nullptr) == SQLITE_OK && sqlite3_step(st) == SQLITE_ROW)
    t->rows = std::max(1.0, sqlite3_column_double(st, 0));
  sqlite3_finalize(st);
  const int rc = sqlite3_declare_vtab(db, decl.c_str());
  if (rc != SQLITE_OK) {
    *error = sqlite3_mprintf("bodies: %s", sqlite3_errmsg(db));
    return rc;
  }
  *out = t.release();
  return SQLITE_OK;
}

int disconnect(sqlite3_vtab* vtab) {
  delete static_cast<Table*>(vtab);
  return SQLITE_OK;
}

// The SQL operator of a constraint that can go into the inner statement, or null.
const char* inner_operator(unsigned char op, bool& has_argument) {
  has_argument = true;
  switch (op) {
    case SQLITE_INDEX_CONSTRAINT_EQ: return "=";
    case SQLITE_INDEX_CONSTRAINT_GT: return ">";
    case SQLITE_INDEX_CONSTRAINT_LE: return "<=";
    case SQLITE_INDEX_CONSTRAINT_LT: return "<";
    case SQLITE_INDEX_CONSTRAINT_GE: return ">=";
    case SQLITE_INDEX_CONSTRAINT_NE: return "<>";
    case SQLITE_INDEX_CONSTRAINT_IS: return "IS";
    case SQLITE_INDEX_CONSTRAINT_ISNOT: return "IS NOT";
    case SQLITE_INDEX_CONSTRAINT_ISNULL: has_argument = false; return "IS NULL";
    case SQLITE_INDEX_CONSTRAINT_ISNOTNULL: has_argument = false; return "IS NOT NULL";
    default: return nullptr;  // LIKE, GLOB, MATCH, REGEXP, LIMIT, OFFSET, functions: SQLite's own
  }
}

// idxStr: the columns read (a hex mask), '|', the inner WHERE (with ?1, ?2, ... for xFilter's
// arguments in order). idxNum: 1 when the mesh is read.
int best_index(sqlite3_vtab* vtab, sqlite3_index_info* info) {
  auto* t = static_cast<Table*>(vtab);
  const int columns = t->mesh_column();
  std::string where;
  int arguments = 0;
  double rows = t->rows;
  bool unique = false;
  for (int i = 0; i < info->nConstraint; ++i) {
    const auto& c = info->aConstraint[i];
    if (!c.usable || c.iColumn < 0 || c.iColumn >= columns) continue;
    bool has_argument = true;
    const char* op = inner_operator(c.op, has_argument);
    // Another collation than the column's own could accept rows the inner statement's
    // comparison would not: such constraints stay with SQLite.
    const char* collation = sqlite3_vtab_collation(info, i);
    if (!op || (collation && sqlite3_stricmp(collation, "BINARY") != 0)) continue;
    if (!where.empty()) where += " AND ";
    where += store::sql_identifier(t->columns[static_cast<std::size_t>(c.iColumn)]) + " " + op;
    if (has_argument) {
      where += " ?" + std::to_string(++arguments);
      info->aConstraintUsage[i].argvIndex = arguments;
    }
    // SQLite checks every constraint again (omit stays 0): the inner statement only narrows.
    const std::string& name = t->columns[static_cast<std::size_t>(c.iColumn)];
    if (c.op == SQLITE_INDEX_CONSTRAINT_EQ || c.op == SQLITE_INDEX_CONSTRAINT_IS) {
      if (name == "subject_id" || name == "fit_id" || name == "subject") rows = 1, unique = true;
      else rows /= 10;
    } else if (c.op == SQLITE_INDEX_CONSTRAINT_ISNULL || c.op == SQLITE_INDEX_CONSTRAINT_ISNOTNULL) {
      rows /= 2;
    } else if (c.op != SQLITE_INDEX_CONSTRAINT_NE && c.op != SQLITE_INDEX_CONSTRAINT_ISNOT) {
      rows /= 3;
    }
  }
  const bool mesh = (info->colUsed >> std::min(columns, 63)) & 1;
  char mask[32];
  std::snprintf(mask, sizeof mask, "%llx|", static_cast<unsigned long long>(info->colUsed));
  info->idxStr = sqlite3_mprintf("%s%s", mask, where.c_str());
  info->needToFreeIdxStr = 1;
  info->idxNum = mesh ? 1 : 0;
  rows = std::max(rows, 1.0);
  info->estimatedRows = static_cast<sqlite3_int64>(rows);
  info->estimatedCost = rows * (mesh ? 100.0 : 1.0) + 10.0;  // a body costs its decoding
  if (unique) info->idxFlags |= SQLITE_INDEX_SCAN_UNIQUE;
  return SQLITE_OK;
}

int open(sqlite3_vtab*, sqlite3_vtab_cursor** out) {
  *out = new Cursor();
  return SQLITE_OK;
}

int close(sqlite3_vtab_cursor* cur) {
  auto* c = static_cast<Cursor*>(cur);
  c->table()->context->decode_ahead().withdraw(c->owner());
  sqlite3_finalize(c->stmt);
  delete c;
  return SQLITE_OK;
}

// The inner statement's error, as the table's.
int inner_error(Cursor* c, int rc) {
  return fail(c->pVtab, sqlite3_errmsg(c->table()->db), rc);
}

// Reads one more row ahead and queues its fit. False at the end.
int read_ahead(Cursor* c, bool& got) {
  got = false;
  if (c->inner_done) return SQLITE_OK;
  const int rc = sqlite3_step(c->stmt);
  if (rc == SQLITE_DONE) {
    c->inner_done = true;
    return SQLITE_OK;
  }
  if (rc != SQLITE_ROW) return inner_error(c, rc);
  Row row;
  const int n = sqlite3_column_count(c->stmt);
  row.values.assign(static_cast<std::size_t>(n), nullptr);
  for (int j = 0; j < n; ++j)
    if (j != c->payload_column) {
      row.values[static_cast<std::size_t>(j)] = sqlite3_value_dup(sqlite3_column_value(c->stmt, j));
      if (!row.values[static_cast<std::size_t>(j)]) return SQLITE_NOMEM;
    }
  row.rowid = sqlite3_column_int64(c->stmt, c->rowid_column);
  row.template_id = sqlite3_column_int64(c->stmt, c->template_column);
  const auto* blob = static_cast<const char*>(sqlite3_column_blob(c->stmt, c->payload_column));
  row.payload = std::make_shared<const std::string>(blob ? blob : "", static_cast<std::size_t>(sqlite3_column_bytes(c->stmt, c->payload_column)));
  BodyContext& context = *c->table()->context;
  try {
    row.key = BodyContext::stored_body_key(row.template_id, *row.payload);
    context.decode_ahead().submit(c->owner(), row.key, context.codec(row.template_id), row.payload);
  } catch (const Error&) {
    // A template that is not there: nothing to decode ahead; the functions say so.
  }
  c->rows.push_back(std::move(row));
  got = true;
  return SQLITE_OK;
}

// How many rows to hold ahead: enough for every worker to have one in hand and one queued.
std::size_t depth(const BodyContext& context) { return 2 + 2 * static_cast<std::size_t>(context.decode_ahead().workers()); }

int next(sqlite3_vtab_cursor* cur) {
  auto* c = static_cast<Cursor*>(cur);
  if (!c->ahead) {
    const int rc = sqlite3_step(c->stmt);
    c->at_row = rc == SQLITE_ROW;
    return rc == SQLITE_ROW || rc == SQLITE_DONE ? SQLITE_OK : inner_error(c, rc);
  }
  BodyContext& context = *c->table()->context;
  if (!c->rows.empty()) {
    // A row SQLite passed without reading its mesh (a condition it checks itself): its
    // decoding, if not begun, is not needed.
    context.decode_ahead().withdraw(c->owner(), &c->rows.front().key);
    c->rows.pop_front();
  }
  while (c->rows.size() < depth(context)) {
    bool got = false;
    if (const int rc = read_ahead(c, got); rc != SQLITE_OK) return rc;
    if (!got) break;
  }
  return SQLITE_OK;
}

// The statement over main.bodies for a plan (best_index's idxNum and idxStr): the columns the
// outer statement reads, in order, the subject's id, then with the mesh the fit's template
// and blob. `inner_of`
// gets, for each of the table's columns, its column in the statement (-1: not read).
std::string inner_sql(const std::vector<std::string>& columns, int idx_num, const char* idx_str, std::vector<int>* inner_of) {
  const std::string plan(idx_str ? idx_str : "|");
  const std::size_t bar = plan.find('|');
  const unsigned long long used = std::strtoull(plan.substr(0, bar).c_str(), nullptr, 16);
  const std::string where = bar == std::string::npos ? std::string() : plan.substr(bar + 1);
  std::string select;
  if (inner_of) inner_of->assign(columns.size() + 1, -1);
  int n = 0;
  for (std::size_t i = 0; i < columns.size(); ++i)
    if ((used >> std::min<std::size_t>(i, 63)) & 1) {  // bit 63 stands for every column from the 64th on
      select += std::string(n ? ", " : "") + store::sql_identifier(columns[i]);
      if (inner_of) (*inner_of)[i] = n;
      ++n;
    }
  // The subject's id is the table's rowid: SQLite tells rows apart by it when it unites the
  // scans of an OR's terms, so it must be the row's own, not a count.
  select += std::string(n ? ", " : "") + "subject_id";
  if (idx_num & 1) select += ", template_id, (SELECT positions FROM main.fits WHERE id = fit_id)";
  return "SELECT " + select + " FROM main.bodies" + (where.empty() ? "" : " WHERE " + where);
}

int filter(sqlite3_vtab_cursor* cur, int idx_num, const char* idx_str, int argc, sqlite3_value** argv) {
  auto* c = static_cast<Cursor*>(cur);
  Table* t = c->table();
  c->ahead = idx_num & 1;
  const std::string sql = inner_sql(t->columns, idx_num, idx_str, &c->inner_of);
  t->context->decode_ahead().withdraw(c->owner());
  c->rows.clear();
  if (sql != c->stmt_sql) {
    sqlite3_finalize(c->stmt);
    c->stmt = nullptr;
    c->stmt_sql.clear();
    if (sqlite3_prepare_v3(t->db, sql.c_str(), -1, SQLITE_PREPARE_PERSISTENT, &c->stmt, nullptr) != SQLITE_OK)
      return fail(cur->pVtab, std::string("bodies: ") + sqlite3_errmsg(t->db));
    c->stmt_sql = sql;
  } else {
    sqlite3_reset(c->stmt);
    sqlite3_clear_bindings(c->stmt);
  }
  // The subject's id, then with the mesh the fit's template and blob, are the last columns.
  const int count = sqlite3_column_count(c->stmt);
  c->rowid_column = c->ahead ? count - 3 : count - 1;
  c->template_column = c->ahead ? count - 2 : -1;
  c->payload_column = c->ahead ? count - 1 : -1;
  for (int i = 0; i < argc; ++i)
    if (sqlite3_bind_value(c->stmt, i + 1, argv[i]) != SQLITE_OK) return inner_error(c, SQLITE_ERROR);
  c->inner_done = false;
  return next(cur);
}

int eof(sqlite3_vtab_cursor* cur) {
  auto* c = static_cast<Cursor*>(cur);
  return c->ahead ? c->rows.empty() : !c->at_row;
}

int column(sqlite3_vtab_cursor* cur, sqlite3_context* ctx, int i) {
  auto* c = static_cast<Cursor*>(cur);
  Table* t = c->table();
  if (i == t->mesh_column()) {
    // Only asked for when the plan reads the mesh, which reads ahead.
    const Row& row = c->rows.front();
    try {
      const auto n = static_cast<std::uint32_t>(t->context->template_record(row.template_id).rest_positions.rows());
      char* out = static_cast<char*>(sqlite3_malloc64(kMeshHeaderBytes + row.payload->size()));
      if (!out) return SQLITE_NOMEM;
      write_mesh_header({MeshEncoding::stored_fit, row.template_id, n}, out);
      std::copy(row.payload->begin(), row.payload->end(), out + kMeshHeaderBytes);
      sqlite3_result_blob64(ctx, out, kMeshHeaderBytes + row.payload->size(), sqlite3_free);
    } catch (const std::exception& e) {
      sqlite3_result_error(ctx, e.what(), -1);
    }
    return SQLITE_OK;
  }
  const int j = c->inner_of[static_cast<std::size_t>(i)];
  if (j < 0) {
    sqlite3_result_null(ctx);
  } else if (c->ahead) {
    sqlite3_result_value(ctx, c->rows.front().values[static_cast<std::size_t>(j)]);
  } else {
    sqlite3_result_value(ctx, sqlite3_column_value(c->stmt, j));
  }
  return SQLITE_OK;
}

int rowid(sqlite3_vtab_cursor* cur, sqlite3_int64* out) {
  auto* c = static_cast<Cursor*>(cur);
  *out = c->ahead ? c->rows.front().rowid : sqlite3_column_int64(c->stmt, c->rowid_column);
  return SQLITE_OK;
}

sqlite3_module make_module() {
  sqlite3_module m{};
  m.iVersion = 0;
  m.xCreate = connect;
  m.xConnect = connect;
  m.xBestIndex = best_index;
  m.xDisconnect = disconnect;
  m.xDestroy = disconnect;
  m.xOpen = open;
  m.xClose = close;
  m.xFilter = filter;
  m.xNext = next;
  m.xEof = eof;
  m.xColumn = column;
  m.xRowid = rowid;
  return m;
}

const sqlite3_module kModule = make_module();

}  // namespace

std::string bodies_table_statement(sqlite3* db, const std::string& detail) {
  // "SCAN b VIRTUAL TABLE INDEX 1:800204|"sex" = ?1": idxNum, then idxStr, which for this
  // table is always a hex mask and a bar.
  const std::string marker = " VIRTUAL TABLE INDEX ";
  const std::size_t at = detail.find(marker);
  if (at == std::string::npos) return "";
  const std::size_t colon = detail.find(':', at + marker.size());
  const std::size_t bar = colon == std::string::npos ? colon : detail.find('|', colon);
  if (bar == std::string::npos || detail.find_first_not_of("0123456789abcdef", colon + 1) != bar) return "";
  std::vector<std::string> columns;
  view_columns(db, columns, nullptr);
  const int idx_num = std::atoi(detail.c_str() + at + marker.size());
  return inner_sql(columns, idx_num, detail.c_str() + colon + 1, nullptr);
}

void create_bodies_table(sqlite3* db, BodyContext& context) {
  if (sqlite3_create_module_v2(db, "bodyspace_bodies", &kModule, &context, nullptr) != SQLITE_OK ||
      sqlite3_exec(db, "CREATE VIRTUAL TABLE temp.bodies USING bodyspace_bodies", nullptr, nullptr, nullptr) != SQLITE_OK)
    throw Error(ErrorKind::database, std::string("adding the mesh column to bodies: ") + sqlite3_errmsg(db));
}

}  // namespace bodyspace::query
