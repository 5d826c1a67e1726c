#include "store/database.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>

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

void remove_abandoned_temporaries(const std::filesystem::path& target, const std::string& infix) {
  std::error_code ec;
  const std::filesystem::path dir = target.has_parent_path() ? target.parent_path() : ".";
  const std::string prefix = target.filename().string() + infix;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string rest = name.substr(prefix.size());
    const std::string digits = rest.substr(0, rest.find_first_not_of("0123456789"));
    if (digits.empty() || digits.size() > 9) continue;
    const pid_t pid = static_cast<pid_t>(std::stol(digits));
    if (::kill(pid, 0) == 0 || errno == EPERM) continue;  // alive
    std::filesystem::remove(entry.path(), ec);
  }
}

void copy_database(const std::filesystem::path& from, const std::filesystem::path& to, bool replace) {
  if (!replace && std::filesystem::exists(to)) throw_usage(to.string() + " exists (replace it with --replace)");
  const Connection db = open_database(from, false);
  remove_abandoned_temporaries(to, ".copying-");
  std::filesystem::path tmp = to;
  tmp += ".copying-" + std::to_string(::getpid());
  std::error_code ec;
  auto remove_tmp = [&] {
    for (const char* suffix : {"", "-journal", "-wal", "-shm"}) std::filesystem::remove(tmp.string() + suffix, ec);
  };
  remove_tmp();
  try {
    Statement copy = db.prepare("VACUUM INTO ?");
    copy.bind(1, tmp.string()).run("copying " + from.string() + " to " + tmp.string());
    // On disk before it takes the name (SQLite leaves the new file unsynced).
    const int fd = ::open(tmp.c_str(), O_RDONLY);
    if (fd < 0 || ::fsync(fd) != 0) {
      if (fd >= 0) ::close(fd);
      throw Error(ErrorKind::database, tmp.string() + ": cannot be synced to disk (copying " + from.string() + ")");
    }
    ::close(fd);
    std::filesystem::rename(tmp, to);
  } catch (const std::filesystem::filesystem_error& e) {
    remove_tmp();
    throw Error(ErrorKind::database, to.string() + ": " + e.code().message() + " (copying " + from.string() + ")");
  } catch (...) {
    remove_tmp();
    throw;
  }
}

std::string migrations_schema_text() {
  const std::filesystem::path tmp =
      std::filesystem::temp_directory_path() / ("bodyspace-schema-" + std::to_string(::getpid()) + ".bodydb");
  std::string text;
  {
    const Connection c = create_database(tmp);
    text = schema_text(c);
  }
  std::error_code ec;
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(tmp.string() + suffix, ec);
  return text;
}

}  // namespace bodyspace::store
