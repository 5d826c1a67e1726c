#include "store/sqlite.h"

#include <sqlite3.h>

#include <atomic>

#include "common/errors.h"

namespace bodyspace::store {

namespace {
// `text` between two `quote`s, each one inside doubled: SQL's one escape, the same for its
// string literals ('...') and its quoted names ("...").
std::string sql_quoted(const std::string& text, char quote) {
  std::string out(1, quote);
  for (char c : text) out += c == quote ? std::string(2, quote) : std::string(1, c);
  return out + quote;
}
}  // namespace

std::string sql_string(const std::string& text) { return sql_quoted(text, '\''); }
std::string sql_identifier(const std::string& name) { return sql_quoted(name, '"'); }

Connection::Connection(const std::filesystem::path& path, Mode mode)
    : path_(path), read_only_(mode == Mode::read_only) {
  int flags = SQLITE_OPEN_NOMUTEX | SQLITE_OPEN_URI;
  flags |= mode == Mode::read_only ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE;
  if (mode == Mode::create) flags |= SQLITE_OPEN_CREATE;
  if (mode != Mode::create && !std::filesystem::exists(path))
    throw Error(ErrorKind::database,
                path.string() + ": no such database (create one with `bodyspace db init " + path.string() + "`)");
  if (sqlite3_open_v2(path.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
    const std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw Error(ErrorKind::database, path.string() + ": cannot open: " + msg);
  }
  sqlite3_extended_result_codes(db_, 1);
  // A writer holds the lock for one subject's transaction (or one model's) at most, so a
  // second writer waits that long and then goes on; readers never block in WAL.
  sqlite3_busy_timeout(db_, busy_timeout_ms());
}

namespace {
std::atomic<int> busy_timeout{10000};
}

int busy_timeout_ms() { return busy_timeout.load(); }

void set_busy_timeout_ms(int milliseconds) {
  if (milliseconds < 0 || milliseconds > 86'400'000)
    throw_usage("the busy timeout must be 0 to 86400000 ms, got " + std::to_string(milliseconds));
  busy_timeout = milliseconds;
}

Connection Connection::borrow(sqlite3* db) {
  Connection c;
  c.db_ = db;
  c.owned_ = false;
  const char* file = sqlite3_db_filename(db, "main");
  c.path_ = file ? file : "";
  c.read_only_ = sqlite3_db_readonly(db, "main") == 1;
  return c;
}

Connection::~Connection() {
  if (db_ && owned_) sqlite3_close_v2(db_);
}

Connection::Connection(Connection&& other) noexcept
    : db_(other.db_), path_(std::move(other.path_)), read_only_(other.read_only_), owned_(other.owned_) {
  other.db_ = nullptr;
}

Connection& Connection::operator=(Connection&& other) noexcept {
  if (this != &other) {
    if (db_ && owned_) sqlite3_close_v2(db_);
    db_ = other.db_;
    path_ = std::move(other.path_);
    read_only_ = other.read_only_;
    owned_ = other.owned_;
    other.db_ = nullptr;
  }
  return *this;
}

void Connection::fail(std::string_view doing) const {
  std::string msg = path_.string() + ": ";
  if (!doing.empty()) msg += std::string(doing) + ": ";
  const int code = sqlite3_extended_errcode(db_);
  if ((code & 0xff) == SQLITE_NOTADB)
    msg += "not an SQLite database (is it a bodyspace .bodydb file?)";
  else if ((code & 0xff) == SQLITE_BUSY)
    msg += "another process is writing to this database and did not finish within " +
           std::to_string(busy_timeout_ms()) + " ms (wait longer with BODYSPACE_BUSY_TIMEOUT_MS)";
  else
    msg += sqlite3_errmsg(db_);
  throw SqliteError(code, msg);
}

bool SqliteError::fatal() const noexcept {
  switch (code_ & 0xff) {
    case SQLITE_FULL:      // disk full
    case SQLITE_IOERR:     // an I/O error, a lost lock (SQLITE_IOERR_LOCK, _UNLOCK, ...) among them
    case SQLITE_READONLY:  // a read-only file or folder
    case SQLITE_CORRUPT:
    case SQLITE_NOTADB:
    case SQLITE_CANTOPEN:
      return true;
    default:
      return false;
  }
}

bool fatal_database_error(const std::exception& e) {
  const auto* s = dynamic_cast<const SqliteError*>(&e);
  return s && s->fatal();
}

void Connection::exec(std::string_view sql, std::string_view doing) {
  const std::string s(sql);
  if (sqlite3_exec(db_, s.c_str(), nullptr, nullptr, nullptr) != SQLITE_OK) fail(doing);
}

Statement Connection::prepare(std::string_view sql) const {
  sqlite3_stmt* stmt = nullptr;
  const char* tail = nullptr;
  if (sqlite3_prepare_v2(db_, sql.data(), static_cast<int>(sql.size()), &stmt, &tail) != SQLITE_OK)
    fail("SQL does not compile");
  Statement st(*this, stmt);
  if (!stmt) throw Error(ErrorKind::database, path_.string() + ": an empty SQL statement");
  for (const char* p = tail; p && p < sql.data() + sql.size(); ++p)
    if (*p != ' ' && *p != '\n' && *p != '\t' && *p != '\r' && *p != ';')
      throw Error(ErrorKind::database, path_.string() + ": only one SQL statement is allowed here, found more: '" +
                                           std::string(p, sql.data() + sql.size()) + "'");
  return st;
}

std::int64_t Connection::scalar(std::string_view sql) const {
  Statement st = prepare(sql);
  if (!st.step()) throw Error(ErrorKind::database, path_.string() + ": no result from: " + std::string(sql));
  return st.int64(0);
}

std::int64_t Connection::last_insert_id() const { return sqlite3_last_insert_rowid(db_); }
int Connection::changes() const { return sqlite3_changes(db_); }

Statement::~Statement() {
  if (stmt_) sqlite3_finalize(stmt_);
}

Statement& Statement::bind(int index, std::int64_t value) {
  if (sqlite3_bind_int64(stmt_, index, value) != SQLITE_OK) connection_->fail("binding a value");
  return *this;
}
Statement& Statement::bind(int index, double value) {
  if (sqlite3_bind_double(stmt_, index, value) != SQLITE_OK) connection_->fail("binding a value");
  return *this;
}
Statement& Statement::bind(int index, std::string_view text) {
  if (sqlite3_bind_text64(stmt_, index, text.data(), text.size(), SQLITE_TRANSIENT, SQLITE_UTF8) != SQLITE_OK)
    connection_->fail("binding a value");
  return *this;
}
Statement& Statement::bind_blob(int index, std::string_view bytes) {
  if (sqlite3_bind_blob64(stmt_, index, bytes.data(), bytes.size(), SQLITE_TRANSIENT) != SQLITE_OK)
    connection_->fail("binding a value");
  return *this;
}
Statement& Statement::bind_null(int index) {
  if (sqlite3_bind_null(stmt_, index) != SQLITE_OK) connection_->fail("binding a value");
  return *this;
}

bool Statement::step(std::string_view doing) {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  connection_->fail(doing.empty() ? std::string_view("running SQL") : doing);
}

void Statement::run(std::string_view doing) {
  while (step(doing)) {
  }
}

void Statement::finalize() {
  if (stmt_) sqlite3_finalize(stmt_);
  stmt_ = nullptr;
}

void Statement::reset() {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

int Statement::columns() const { return sqlite3_column_count(stmt_); }
std::string Statement::column_name(int i) const { return sqlite3_column_name(stmt_, i); }
bool Statement::is_null(int i) const { return sqlite3_column_type(stmt_, i) == SQLITE_NULL; }
std::int64_t Statement::int64(int i) const { return sqlite3_column_int64(stmt_, i); }
double Statement::real(int i) const { return sqlite3_column_double(stmt_, i); }
std::string Statement::text(int i) const {
  const auto* p = sqlite3_column_text(stmt_, i);
  return p ? std::string(reinterpret_cast<const char*>(p), static_cast<size_t>(sqlite3_column_bytes(stmt_, i)))
           : std::string();
}
std::string_view Statement::blob(int i) const {
  const void* p = sqlite3_column_blob(stmt_, i);
  return p ? std::string_view(static_cast<const char*>(p), static_cast<size_t>(sqlite3_column_bytes(stmt_, i)))
           : std::string_view();
}

Transaction::Transaction(Connection& connection) : connection_(connection) {
  connection_.exec("BEGIN IMMEDIATE", "starting a transaction");
}

Transaction::~Transaction() {
  if (open_) sqlite3_exec(connection_.handle(), "ROLLBACK", nullptr, nullptr, nullptr);
}

void Transaction::commit() {
  connection_.exec("COMMIT", "committing");
  open_ = false;
}

}  // namespace bodyspace::store
