// A thin RAII layer over the SQLite C API: a connection, prepared statements with typed
// binds and columns, and a transaction guard that rolls back unless committed. Every
// SQLite failure becomes an Error(database) that names the database file and what was
// being done.
#pragma once
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "common/errors.h"

struct sqlite3;
struct sqlite3_stmt;

namespace bodyspace::store {

/// An SQLite failure: Error(database) with SQLite's extended result code.
class SqliteError : public Error {
 public:
  SqliteError(int code, const std::string& message) : Error(ErrorKind::database, message), code_(code) {}
  int code() const noexcept { return code_; }
  /// Whether no later write to the database can succeed either: the disk is full, an I/O
  /// error, the file is read-only or damaged, or its lock was lost. A batch of writes stops at
  /// such an error rather than fail each of its remaining rows the same way.
  bool fatal() const noexcept;

 private:
  int code_;
};
/// Whether `e` is a fatal SqliteError (see SqliteError::fatal).
bool fatal_database_error(const std::exception& e);

/// How long a writer waits for another one's lock, for every connection opened after it is
/// set: 10 s unless set_busy_timeout_ms changed it (the CLI does, from
/// BODYSPACE_BUSY_TIMEOUT_MS).
int busy_timeout_ms();
/// \throw Error(usage) outside 0 .. 86400000.
void set_busy_timeout_ms(int milliseconds);

/// The SQL string literal for `text` ('...' with quotes doubled).
std::string sql_string(const std::string& text);
/// The SQL quoted identifier for `name` ("..." with quotes doubled).
std::string sql_identifier(const std::string& name);

class Statement;

class Connection {
 public:
  enum class Mode { read_only, read_write, create };
  /// \throw Error(database) when the file cannot be opened (or, read-only, does not exist).
  Connection(const std::filesystem::path& path, Mode mode);
  /// A connection someone else opened and closes (the host of the SQLite extension): used,
  /// never closed. Its path is its main database's file ("" in memory).
  static Connection borrow(sqlite3* db);
  ~Connection();
  Connection(Connection&& other) noexcept;
  Connection& operator=(Connection&& other) noexcept;
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  /// Runs one or more statements without results.
  void exec(std::string_view sql, std::string_view doing = {});
  /// One statement. \throw Error(database) when it does not compile, or holds more than one statement.
  Statement prepare(std::string_view sql) const;
  /// The single integer a query yields (e.g. a count or a pragma).
  std::int64_t scalar(std::string_view sql) const;

  std::int64_t last_insert_id() const;
  /// Rows the last INSERT/UPDATE/DELETE changed.
  int changes() const;
  const std::filesystem::path& path() const { return path_; }
  bool read_only() const { return read_only_; }
  sqlite3* handle() const { return db_; }

  /// Error(database) naming the file, what was being done and SQLite's message.
  [[noreturn]] void fail(std::string_view doing) const;

 private:
  Connection() = default;
  sqlite3* db_ = nullptr;
  std::filesystem::path path_;
  bool read_only_ = false;
  bool owned_ = true;
};

/// A compiled statement, finalised when it goes (the one SQLite statement type of the project:
/// the query engine adopts the statements it compiles itself into it).
class Statement {
 public:
  /// Adopts `stmt` (may be null: an empty statement).
  Statement(const Connection& connection, sqlite3_stmt* stmt) : connection_(&connection), stmt_(stmt) {}
  ~Statement();
  Statement(Statement&& other) noexcept : connection_(other.connection_), stmt_(other.stmt_) { other.stmt_ = nullptr; }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  Statement& bind(int index, std::int64_t value);
  Statement& bind(int index, int value) { return bind(index, static_cast<std::int64_t>(value)); }
  Statement& bind(int index, double value);
  Statement& bind(int index, std::string_view text);
  Statement& bind(int index, const char* text) { return bind(index, std::string_view(text)); }
  Statement& bind(int index, const std::string& text) { return bind(index, std::string_view(text)); }
  Statement& bind_blob(int index, std::string_view bytes);
  Statement& bind_null(int index);
  template <class T>
  Statement& bind(int index, const std::optional<T>& value) {
    return value ? bind(index, *value) : bind_null(index);
  }

  /// Advances: true while a row is there. \throw Error(database) on failure (a constraint, ...).
  bool step(std::string_view doing = {});
  /// Runs to completion (for statements without results).
  void run(std::string_view doing = {});
  void reset();
  /// Finalises now (a read statement's lock released before a write, say); the object is then empty.
  void finalize();
  sqlite3_stmt* handle() const { return stmt_; }

  int columns() const;
  std::string column_name(int i) const;
  bool is_null(int i) const;
  std::int64_t int64(int i) const;
  double real(int i) const;
  std::string text(int i) const;
  /// The blob's bytes, valid until the next step/reset.
  std::string_view blob(int i) const;

 private:
  const Connection* connection_;
  sqlite3_stmt* stmt_;
};

/// BEGIN IMMEDIATE on construction; ROLLBACK on destruction unless commit() ran.
class Transaction {
 public:
  explicit Transaction(Connection& connection);
  ~Transaction();
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void commit();

 private:
  Connection& connection_;
  bool open_ = true;
};

}  // namespace bodyspace::store
