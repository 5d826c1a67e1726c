// Opening a `.bodydb`: an ordinary SQLite file marked with bodyspace's application id, its
// schema version in `PRAGMA user_version` (the number of migrations applied), WAL journal,
// foreign keys on. A file that is not a bodyspace database, or one from a newer bodyspace,
// is refused; an older one must be migrated first (`bodyspace db migrate`).
#pragma once
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "store/sqlite.h"

namespace bodyspace::store {

/// PRAGMA application_id of every bodyspace database ("body").
constexpr int kApplicationId = 0x626f6479;

struct Migration {
  std::string_view name;  ///< e.g. "0001_initial.sql"
  std::string_view sql;
};
/// migrations/*.sql, compiled in, in order.
const std::vector<Migration>& migrations();
/// The schema version this bodyspace writes: the number of migrations.
int schema_version();

/// Opens an existing database for reading or writing.
/// \throw Error(database) when it is missing, not a bodyspace database, newer than this
/// bodyspace, or older (then the message says to run `bodyspace db migrate`).
Connection open_database(const std::filesystem::path& path, bool writable);

/// Creates a new database with the current schema, all of it in one transaction. An empty
/// SQLite file (a creation that was killed) is taken over. \throw Error(database) when the
/// file exists and holds anything.
Connection create_database(const std::filesystem::path& path);

/// Whether `path` is a file with bodyspace's schema in it (of any version): what
/// `import --create` leaves alone. False for a missing, empty or schema-less file.
/// \throw Error(database) when it is SQLite of another application or not SQLite.
bool is_bodyspace_database(const std::filesystem::path& path);

/// Applies the pending migrations, each in its own transaction. Returns how many ran.
int migrate_database(const std::filesystem::path& path);

/// A consistent copy of `from` at `to` (SQLite's VACUUM INTO: one read transaction, so a
/// writer may go on meanwhile), written beside `to` and renamed into place, so `to` is
/// whole or absent: what moves a shard from node-local scratch to a shared folder.
/// \throw Error(usage) when `to` exists and `replace` is false; Error(database) naming the
/// file when `from` is not a current bodyspace database or the copy fails.
void copy_database(const std::filesystem::path& from, const std::filesystem::path& to, bool replace);

/// A writer killed part-way leaves its temporary files (TARGET<infix>PID, with SQLite's
/// -wal/-shm/-journal) beside TARGET: nothing else, since TARGET appears only by the final
/// rename. They are removed when no process of that id is running; one that is running may
/// be another writer of the same TARGET, and is left alone.
void remove_abandoned_temporaries(const std::filesystem::path& target, const std::string& infix);

/// The schema as SQLite holds it: every table, index, view and trigger, one statement each
/// ending in ";", in type-then-name order (what schema/schema.sql records).
std::string schema_text(const Connection& db);
/// The same for the schema the migrations make (`bodyspace db schema`), read off a new database
/// made in the temporary folder and removed.
std::string migrations_schema_text();

}  // namespace bodyspace::store
