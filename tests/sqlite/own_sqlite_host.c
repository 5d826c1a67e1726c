// A client with SQLite built in (Debian's libsqlite3.a, linked statically) that loads an
// extension: extension_test.sh checks that bodyspace's refuses to load into it, by name.
// usage: own_sqlite_host EXTENSION   (exit 0: loaded; 1: refused, the message printed)
#include <sqlite3.h>
#include <stdio.h>

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  sqlite3* db = NULL;
  char* err = NULL;
  sqlite3_open(":memory:", &db);
  sqlite3_enable_load_extension(db, 1);
  const int rc = sqlite3_load_extension(db, argv[1], NULL, &err);
  printf("%s\n", err ? err : "loaded");
  sqlite3_free(err);
  sqlite3_close(db);
  return rc == SQLITE_OK ? 0 : 1;
}
