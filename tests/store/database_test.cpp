#include <catch2/catch.hpp>

#include <sqlite3.h>

#include "common/errors.h"
#include "common/file_util.h"
#include "helpers.h"
#include "store/database.h"

using namespace bodyspace;
using Catch::Matchers::Contains;

namespace {
// schema/schema.sql without its leading comment lines.
std::string recorded_schema() {
  const std::string text = read_file(std::filesystem::path(BODYSPACE_SOURCE_DIR) / "schema" / "schema.sql");
  size_t at = 0;
  while (at < text.size() && (text.compare(at, 2, "--") == 0 || text[at] == '\n')) at = text.find('\n', at) + 1;
  return text.substr(at);
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::database);
    return e.what();
  }
  FAIL("no error");
  return {};
}
}  // namespace

TEST_CASE("the migrations produce exactly schema/schema.sql", "[store][schema]") {
  test::TempDir dir;
  const store::Connection db = store::create_database(dir / "a.bodydb");
  CHECK(store::schema_text(db) == recorded_schema());
  CHECK(db.scalar("PRAGMA user_version") == store::schema_version());
  CHECK(db.scalar("PRAGMA application_id") == store::kApplicationId);
  CHECK(db.scalar("PRAGMA foreign_keys") == 1);
  store::Connection again = store::open_database(dir / "a.bodydb", true);
  {
    store::Statement st = again.prepare("PRAGMA journal_mode");
    REQUIRE(st.step());
    CHECK(st.text(0) == "wal");
  }
}

TEST_CASE("foreign, newer, older and non-SQLite files are refused with a clear message", "[store][schema]") {
  test::TempDir dir;
  test::write_text(dir / "text.bodydb", "this is not a database, just some text that is long enough to have a header\n");
  CHECK_THAT(error_of([&] { store::open_database(dir / "text.bodydb", false); }), Contains("text.bodydb") && Contains("not an SQLite database"));
  {
    store::Connection other(dir / "other.db", store::Connection::Mode::create);
    other.exec("CREATE TABLE t (x)");
  }
  CHECK_THAT(error_of([&] { store::open_database(dir / "other.db", false); }), Contains("not a bodyspace database"));
  {
    store::Connection newer = store::create_database(dir / "newer.bodydb");
    newer.exec("PRAGMA user_version = " + std::to_string(store::schema_version() + 1));
  }
  CHECK_THAT(error_of([&] { store::open_database(dir / "newer.bodydb", true); }), Contains("newer bodyspace"));
  CHECK_THAT(error_of([&] { store::migrate_database(dir / "newer.bodydb"); }), Contains("newer bodyspace"));
  {
    // A database from before the first migration: bodyspace's mark, no schema yet.
    store::Connection older(dir / "older.bodydb", store::Connection::Mode::create);
    older.exec("PRAGMA application_id = " + std::to_string(store::kApplicationId));
  }
  CHECK_THAT(error_of([&] { store::open_database(dir / "older.bodydb", false); }), Contains("bodyspace db migrate"));
  CHECK(store::migrate_database(dir / "older.bodydb") == store::schema_version());
  CHECK(store::migrate_database(dir / "older.bodydb") == 0);
  const store::Connection migrated = store::open_database(dir / "older.bodydb", false);
  CHECK(store::schema_text(migrated) == recorded_schema());
  CHECK_THAT(error_of([&] { store::open_database(dir / "missing.bodydb", false); }), Contains("no such database"));
  CHECK_THAT(error_of([&] { store::create_database(dir / "older.bodydb"); }), Contains("already exists"));
}

TEST_CASE("a statement is one statement, read-only connections do not write", "[store]") {
  test::TempDir dir;
  { store::create_database(dir / "a.bodydb"); }
  const store::Connection db = store::open_database(dir / "a.bodydb", false);
  CHECK_THROWS_AS(db.prepare("SELECT 1; DROP TABLE subjects"), Error);
  store::Connection ro = store::open_database(dir / "a.bodydb", false);
  CHECK_THROWS_AS(ro.exec("DELETE FROM subjects"), Error);
}
