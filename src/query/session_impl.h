// The inside of a query session, shared by the files that plan and run its kinds of
// statement (plan_select.cpp, model_statements.cpp, export_bodies.cpp): the connection with the
// body functions and table functions, the sandbox (sandbox.h), compiling and stepping with
// errors that point into the source, and the result rows a statement makes itself.
#pragma once
#include <sqlite3.h>

#include <chrono>
#include <cstring>
#include <map>
#include <memory>
#include <variant>

#include "app/model_building.h"
#include "common/errors.h"
#include "common/table.h"
#include "query/bodies_table.h"
#include "query/body_context.h"
#include "query/connection_install.h"
#include "query/functions.h"
#include "query/measurement_tables.h"
#include "query/model_tables.h"
#include "query/plan.h"
#include "query/sandbox.h"
#include "query/session.h"
#include "store/database.h"

namespace bodyspace::query {
namespace detail {

using Clock = std::chrono::steady_clock;

// The engine's statements are the store's (one wrapper), compiled here with the engine's own
// checks (offsets, one statement, read-only).
using Stmt = store::Statement;

inline std::vector<std::string> column_names(sqlite3_stmt* s) {
  std::vector<std::string> out;
  for (int i = 0; i < sqlite3_column_count(s); ++i) out.emplace_back(sqlite3_column_name(s, i));
  return out;
}

inline void read_cells(sqlite3_stmt* s, std::vector<Cell>& cells) {
  cells.resize(static_cast<std::size_t>(sqlite3_column_count(s)));
  for (int i = 0; i < static_cast<int>(cells.size()); ++i) {
    Cell& c = cells[static_cast<std::size_t>(i)];
    switch (sqlite3_column_type(s, i)) {
      case SQLITE_INTEGER:
        c = {Cell::integer, sqlite3_column_int64(s, i), 0, {}};
        break;
      case SQLITE_FLOAT:
        c = {Cell::real, 0, sqlite3_column_double(s, i), {}};
        break;
      case SQLITE_TEXT: {
        const auto* t = reinterpret_cast<const char*>(sqlite3_column_text(s, i));
        c = {Cell::text, 0, 0, std::string_view(t, static_cast<std::size_t>(sqlite3_column_bytes(s, i)))};
        break;
      }
      case SQLITE_BLOB: {
        const auto* b = static_cast<const char*>(sqlite3_column_blob(s, i));
        c = {Cell::blob, 0, 0, std::string_view(b, static_cast<std::size_t>(sqlite3_column_bytes(s, i)))};
        break;
      }
      default:
        c = {};
        break;
    }
  }
}

// One cell of a statement's own result (counts, shares, names), owning its text.
using Value = std::variant<std::int64_t, double, std::string>;

// The rows of a statement's own result (CREATE MODEL's summary, EXPLAIN's plan, ...).
inline void emit(ResultSink& sink, const std::vector<std::string>& columns,
                 const std::vector<std::vector<Value>>& rows) {
  sink.begin(columns);
  std::vector<Cell> cells;
  for (const auto& r : rows) {
    cells.clear();
    for (const auto& v : r) {
      if (const auto* i = std::get_if<std::int64_t>(&v))
        cells.push_back({Cell::integer, *i, 0, {}});
      else if (const auto* d = std::get_if<double>(&v))
        cells.push_back({Cell::real, 0, *d, {}});
      else
        cells.push_back({Cell::text, 0, 0, std::get<std::string>(v)});
    }
    sink.row(cells);
  }
  sink.end();
}

// A plan as EXPLAIN's result: one text column, a line a row.
inline void emit_plan(ResultSink& sink, const std::vector<std::string>& lines) {
  std::vector<std::vector<Value>> rows;
  for (const auto& l : lines) rows.push_back({l});
  emit(sink, {"plan"}, rows);
}

}  // namespace detail

using namespace detail;

struct Session::Impl {
  SessionOptions options;
  store::Connection db;
  BodyContext context;
  std::vector<std::unique_ptr<TableFunction>> tables;
  std::unique_ptr<Sandbox> sandbox;  // installed once the session's own objects are made

  Impl(const std::filesystem::path& path, SessionOptions o)
      : options(std::move(o)),
        db(store::open_database(path, false)),
        context(db, options.decode_threads < 0 ? DecodeAhead::default_workers() : options.decode_threads) {
    context.base_dir = options.base_dir;
    context.max_synthesize = options.max_synthesize;
    context.cancelled = [this] { return sandbox->past_deadline(); };
    sqlite3* h = db.handle();
    sqlite3_limit(h, SQLITE_LIMIT_ATTACHED, 0);
    sqlite3_db_config(h, SQLITE_DBCONFIG_ENABLE_LOAD_EXTENSION, 0, nullptr);
    sqlite3_db_config(h, SQLITE_DBCONFIG_DEFENSIVE, 1, nullptr);
    // With `bodies` and its `mesh` column: a virtual table of this connection (temp.bodies), so
    // that the file stays an ordinary database, and so that fits are decoded ahead on the other
    // cores (bodies_table.h).
    tables = register_body_sql(h, context, true);
    sandbox = std::make_unique<Sandbox>(h, options.max_seconds);
  }

  void start_clock() { sandbox->start_statement(); }

  // Compiles one statement. Errors point into the source through the SQL's map.
  Stmt prepare(const SqlText& sql, const Source& src, std::size_t statement_at) {
    sqlite3_stmt* raw = nullptr;
    const char* tail = nullptr;
    sandbox->clear_denied();
    const int rc = sqlite3_prepare_v2(db.handle(), sql.sql().c_str(), static_cast<int>(sql.sql().size()), &raw, &tail);
    Stmt st(db, raw);
    if (rc != SQLITE_OK) {
      const int off = sqlite3_error_offset(db.handle());
      std::size_t at = off >= 0 ? sql.source_offset(static_cast<std::size_t>(off)) : statement_at;
      if (off < 0) at = guess_offset(sql, sqlite3_errmsg(db.handle()), statement_at);
      std::string message = !sandbox->denied().empty() ? sandbox->denied() : sqlite3_errmsg(db.handle());
      if (message == "incomplete input") {
        // SQLite reached the end still expecting more: point there.
        throw_at(src, sql.source_offset(sql.sql().size() - 1) + 1, "the statement ends too early (incomplete input)");
      }
      throw_at(src, at, message);
    }
    if (!st.handle()) throw_at(src, statement_at, "an empty statement");
    for (const char* p = tail; p && *p; ++p)
      if (!std::isspace(static_cast<unsigned char>(*p)))
        throw_at(src, sql.source_offset(static_cast<std::size_t>(tail - sql.sql().c_str())),
                 "only one statement at a time");
    if (!sqlite3_stmt_readonly(st.handle())) throw_at(src, statement_at, "only statements that read run here");
    return st;
  }

  // SQLite gives no offset for some errors ("no such table: x"): point at the name's first
  // appearance as a word in the statement, if there is one.
  static std::size_t guess_offset(const SqlText& sql, const std::string& message, std::size_t fallback) {
    const auto colon = message.rfind(": ");
    if (message.rfind("no such ", 0) != 0 || colon == std::string::npos) return fallback;
    std::string name = message.substr(colon + 2);
    if (const auto dot = name.rfind('.'); dot != std::string::npos) name = name.substr(dot + 1);
    const std::string& text = sql.sql();
    auto word = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
    for (std::size_t at = text.find(name); at != std::string::npos; at = text.find(name, at + 1))
      if ((at == 0 || !word(text[at - 1])) && (at + name.size() >= text.size() || !word(text[at + name.size()])))
        return sql.source_offset(at);
    return fallback;
  }

  // Steps to the next row; false when done. Errors name the statement's start.
  bool step(sqlite3_stmt* st, const Source& src, std::size_t statement_at) {
    const int rc = sqlite3_step(st);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    if (sandbox->timed_out() || rc == SQLITE_INTERRUPT)
      throw_at(src, statement_at,
               "the statement ran past its time limit of " + fixed(options.max_seconds, 0) + " s (--max-seconds)");
    throw_at(src, statement_at, sqlite3_errmsg(db.handle()));
  }

  void run_sql(const SqlText& sql, const Source& src, std::size_t at, ResultSink& sink) {
    Stmt st = prepare(sql, src, at);
    // The header goes out with the first row (or at the end): a statement that fails
    // before it has a row prints the error alone.
    bool begun = false;
    std::vector<Cell> cells;
    std::int64_t rows = 0;
    while (step(st.handle(), src, at)) {
      if (!begun) sink.begin(column_names(st.handle())), begun = true;
      if (options.max_rows > 0 && ++rows > options.max_rows)
        throw_at(src, at, "the result has more than " + std::to_string(options.max_rows) + " rows (--max-rows)");
      read_cells(st.handle(), cells);
      sink.row(cells);
    }
    if (!begun) sink.begin(column_names(st.handle()));
    sink.end();
  }

  // SQLite's plan of a statement, a line a step, indented by depth.
  std::vector<std::string> query_plan(const SqlText& sql, const Source& src, std::size_t at) {
    Stmt st = prepare(sql, src, at);  // checks it first
    SqlText explain;
    explain.append("EXPLAIN QUERY PLAN ", at, false);
    explain.append(sql);
    sqlite3_stmt* raw = nullptr;
    if (sqlite3_prepare_v2(db.handle(), explain.sql().c_str(), -1, &raw, nullptr) != SQLITE_OK)
      throw_at(src, at, sqlite3_errmsg(db.handle()));
    Stmt plan(db, raw);
    std::vector<std::string> rows;
    std::map<int, int> depth;
    while (step(plan.handle(), src, at)) {
      const int id = sqlite3_column_int(plan.handle(), 0), parent = sqlite3_column_int(plan.handle(), 1);
      depth[id] = depth.count(parent) ? depth[parent] + 1 : 1;
      const std::string indent(static_cast<std::size_t>(2 * depth[id]), ' ');
      const std::string detail = reinterpret_cast<const char*>(sqlite3_column_text(plan.handle(), 3));
      rows.push_back(indent + detail);
      // A scan of the bodies table: what it runs over main.bodies, and SQLite's plan of that.
      const std::string inner = bodies_table_statement(db.handle(), detail);
      if (inner.empty()) continue;
      const bool ahead = inner.find("(SELECT positions") != std::string::npos;
      rows.push_back(indent + "  bodies reads" + (ahead ? " (and decodes fits ahead)" : "") + ": " + inner);
      sqlite3_stmt* inner_raw = nullptr;
      if (sqlite3_prepare_v2(db.handle(), ("EXPLAIN QUERY PLAN " + inner).c_str(), -1, &inner_raw, nullptr) != SQLITE_OK) continue;
      Stmt inner_plan(db, inner_raw);
      std::map<int, int> inner_depth;
      while (step(inner_plan.handle(), src, at)) {
        const int i = sqlite3_column_int(inner_raw, 0), p = sqlite3_column_int(inner_raw, 1);
        inner_depth[i] = inner_depth.count(p) ? inner_depth[p] + 1 : 1;
        rows.push_back(indent + std::string(static_cast<std::size_t>(2 + 2 * inner_depth[i]), ' ') +
                       reinterpret_cast<const char*>(sqlite3_column_text(inner_raw, 3)));
      }
    }
    return rows;
  }

  // EXPLAIN's lines for a statement that reads: "<heading><its SQL>", then SQLite's plan.
  std::vector<std::string> described_sql(const std::string& heading, const SqlText& sql, const Source& src,
                                         std::size_t at) {
    std::vector<std::string> rows = {heading + sql.sql().substr(sql.sql().find_first_not_of(" \t\n"))};
    for (auto& r : query_plan(sql, src, at)) rows.push_back(std::move(r));
    return rows;
  }

  bool model_exists(const std::string& name) { return store::model_exists(db, name); }
  /// CREATE MODEL's execution (model_statements.cpp), from what its plan found.
  void create_model(const CreateModel& c, const Source& src, std::size_t at, const SqlText& members, bool has_fit_id,
                    bool exists, ResultSink& sink);
  /// EXPORT's execution (export_bodies.cpp).
  void export_bodies(const ExportBodies& e, const Source& src, std::size_t at, ResultSink& sink);
  SqlText member_query(const CreateModel& c, const Source& src, std::size_t at, bool& has_fit_id);

  /// The statement planned (plan.h): one kind of plan a kind of statement, each in its file
  /// (plan_select.cpp, model_statements.cpp, export_bodies.cpp).
  std::unique_ptr<Plan> plan(const ParsedStatement& ps, const Source& src);
};

// What every plan of a statement holds: the session, the source, and where the statement starts.
class SessionPlan : public Plan {
 protected:
  SessionPlan(Session::Impl& s, const Source& src, std::size_t at) : s_(s), src_(src), at_(at) {}
  Session::Impl& s_;
  const Source& src_;
  std::size_t at_;
};

std::unique_ptr<Plan> plan_select(Session::Impl& s, const SqlText& sql, const Source& src, std::size_t at);
std::unique_ptr<Plan> plan_create_model(Session::Impl& s, const CreateModel& c, const Source& src, std::size_t at);
std::unique_ptr<Plan> plan_drop_model(Session::Impl& s, const DropModel& d, const Source& src);
std::unique_ptr<Plan> plan_export(Session::Impl& s, const ExportBodies& e, const Source& src, std::size_t at);

}  // namespace bodyspace::query
