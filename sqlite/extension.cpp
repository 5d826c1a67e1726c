// The SQLite loadable extension: `.load libbodyspace_sqlite` in the sqlite3 shell,
// `load_extension("libbodyspace_sqlite")` in Python's sqlite3. SQLite finds the entry point
// by the file's name: sqlite3_bodyspace_init. All the work is the library's
// (query/connection_install.h).
//
// bodyspace calls SQLite directly, through the system's libsqlite3 it links against, not
// through the routines table a host hands its extensions: the library is shared with the
// query shell and the importer. So the host must use that same libsqlite3 (the sqlite3
// shell, Python and most clients on Debian do); one with SQLite built in is refused, since
// its connections are not the system library's.
#include <sqlite3ext.h>
SQLITE_EXTENSION_INIT1

#include <cstring>
#include <exception>
#include <string>

#include "query/connection_install.h"

namespace {

int refuse(char** message, const std::string& why) {
  if (message) {
    *message = static_cast<char*>(sqlite3_api->malloc64(why.size() + 1));
    if (*message) std::memcpy(*message, why.c_str(), why.size() + 1);
  }
  return SQLITE_ERROR;
}

}  // namespace

extern "C" __attribute__((visibility("default"))) int sqlite3_bodyspace_init(sqlite3* db, char** message,
                                                                           const sqlite3_api_routines* api) {
  SQLITE_EXTENSION_INIT2(api);
  // The host's SQLite is the one bodyspace links against when its routines are that library's.
  if (!bodyspace::query::is_linked_sqlite(api->libversion_number))
    return refuse(message, std::string("bodyspace: this program has its own SQLite (") + api->libversion() +
                               "); bodyspace's extension works in hosts that use the system's libsqlite3");
  try {
    bodyspace::query::install_on_connection(db);
  } catch (const std::exception& e) {
    return refuse(message, std::string("bodyspace: ") + e.what());
  }
  return SQLITE_OK;
}

// The name SQLite makes from the file's name (libbodyspace_sqlite.so: its letters after "lib").
extern "C" __attribute__((visibility("default"))) int sqlite3_bodyspacesqlite_init(sqlite3* db, char** message,
                                                                                 const sqlite3_api_routines* api) {
  return sqlite3_bodyspace_init(db, message, api);
}
