#include "store/database.h"

#include "common/errors.h"

namespace bodyspace::store {
namespace {
[[noreturn]] void refuse(const std::filesystem::path& path, const std::string& why) {
  throw Error(ErrorKind::database, path.string() + ": " + why);
}

void set_session_pragmas(Connection& db) {
  db.exec("PRAGMA foreign_keys = ON", "turning foreign keys on");
  // Reading every body of a large database: memory-mapped pages spare a copy and a system
  // call per page.
  db.exec("PRAGMA mmap_size = 1073741824", "setting mmap_size");
  if (!db.read_only()) db.exec("PRAGMA synchronous = NORMAL", "setting synchronous");  // safe in WAL: a crash loses no commit
}

// -1: an empty file (no schema yet); else the file's schema version (0: marked as bodyspace's
// but no migration applied). Refuses files of other applications.
int version_of(const Connection& db) {
  // Reading the header also tells whether the file is SQLite at all.
  const std::int64_t app = db.scalar("PRAGMA application_id");
  const std::int64_t version = db.scalar("PRAGMA user_version");
  const std::int64_t objects = db.scalar("SELECT count(*) FROM sqlite_master");
  if (app != kApplicationId) {
    if (app == 0 && version == 0 && objects == 0) return -1;
    refuse(db.path(), "not a bodyspace database (an SQLite file of another application)");
  }
  return static_cast<int>(version);
}

void run_migration(Connection& db, int v) {
  const Migration& m = migrations()[static_cast<size_t>(v)];
  db.exec(m.sql, "migration " + std::string(m.name));
  db.exec("PRAGMA application_id = " + std::to_string(kApplicationId));
  db.exec("PRAGMA user_version = " + std::to_string(v + 1));
}

// Migrating an existing database: one transaction a migration, so each step is whole.
void apply(Connection& db, int from) {
  for (int v = from; v < schema_version(); ++v) {
    Transaction tx(db);
    run_migration(db, v);
    tx.commit();
  }
}
}  // namespace

int schema_version() { return static_cast<int>(migrations().size()); }

Connection open_database(const std::filesystem::path& path, bool writable) {
  Connection db(path, writable ? Connection::Mode::read_write : Connection::Mode::read_only);
  const int v = version_of(db);
  if (v < 0) refuse(path, "an empty file, not a bodyspace database yet (create one with `bodyspace db init` or `import --create`)");
  if (v > schema_version())
    refuse(path, "made by a newer bodyspace (schema version " + std::to_string(v) + "; this one knows up to " +
                     std::to_string(schema_version()) + "): upgrade bodyspace to use it");
  if (v < schema_version())
    refuse(path, "schema version " + std::to_string(v) + " is older than this bodyspace's " + std::to_string(schema_version()) +
                     ": run `bodyspace db migrate " + path.string() + "` first");
  set_session_pragmas(db);
  return db;
}

Connection create_database(const std::filesystem::path& path) {
  std::error_code ec;
  const bool exists = std::filesystem::exists(path, ec) && std::filesystem::file_size(path, ec) > 0;
  Connection db(path, exists ? Connection::Mode::read_write : Connection::Mode::create);
  // A file that is SQLite with nothing in it is a creation that was cut short (killed after
  // the header was written): it is taken over. Anything else is refused.
  if (exists && version_of(db) >= 0) refuse(path, "already exists (bodyspace db init only creates new databases)");
  db.exec("PRAGMA journal_mode = WAL", "switching to WAL");  // persistent: readers never wait for the writer
  // Every migration in one transaction: a new database appears whole or not at all.
  {
    Transaction tx(db);
    for (int v = 0; v < schema_version(); ++v) run_migration(db, v);
    tx.commit();
  }
  set_session_pragmas(db);
  return db;
}

bool is_bodyspace_database(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec) || std::filesystem::file_size(path, ec) == 0) return false;
  const Connection db(path, Connection::Mode::read_only);
  return version_of(db) >= 0;
}

int migrate_database(const std::filesystem::path& path) {
  Connection db(path, Connection::Mode::read_write);
  const int v = version_of(db);
  if (v < 0) refuse(path, "an empty file, not a bodyspace database (create one with `bodyspace db init`)");
  if (v > schema_version())
    refuse(path, "made by a newer bodyspace (schema version " + std::to_string(v) + "; this one knows up to " +
                     std::to_string(schema_version()) + ")");
  db.exec("PRAGMA journal_mode = WAL", "switching to WAL");
  apply(db, v);
  return schema_version() - v;
}

std::string schema_text(const Connection& db) {
  Statement st = db.prepare(
      "SELECT sql FROM sqlite_master WHERE sql IS NOT NULL AND name NOT LIKE 'sqlite_%' "
      "ORDER BY CASE type WHEN 'table' THEN 0 WHEN 'index' THEN 1 WHEN 'view' THEN 2 ELSE 3 END, name");
  std::string out;
  while (st.step()) out += st.text(0) + ";\n\n";
  return out;
}

}  // namespace bodyspace::store
