// bodyspace on a connection that someone else opened and owns: the SQLite extension
// (sqlite/extension.cpp) in the sqlite3 shell, Python's sqlite3 or any client built on the
// system's libsqlite3. It gets what the query language's SQL has: the body functions
// (stature, measure, pca_weight, mean_mesh, ...), the table functions (synthesize, edit,
// fit_markers, fit_scan, components, measurements) and, on a bodyspace database, `bodies`
// with its `mesh` column (temp.bodies, in front of the file's plain view). It does not get the
// query shell's sandbox: the connection is the user's own, with its writes, its attached
// files and no time limit (docs/sqlite.md).
#pragma once
#include <memory>
#include <string>
#include <vector>

struct sqlite3;

namespace bodyspace::query {

class BodyContext;
class TableFunction;

/// What the query language's SQL has, registered on `db` over `context`: the body functions,
/// the table functions (returned: they must live as long as the connection uses them) and,
/// when `with_bodies`, `bodies` with its mesh column. The one list the query session and the
/// extension both install.
std::vector<std::unique_ptr<TableFunction>> register_body_sql(sqlite3* db, BodyContext& context, bool with_bodies);

/// Installs bodyspace on `db`. What it needs is freed when the connection closes.
/// \throw Error(database) naming the file when it is a bodyspace database of another schema
/// version (migrate it first), or when SQLite refuses a registration.
void install_on_connection(sqlite3* db);

/// Whether a host's sqlite3_libversion_number (from the routines table SQLite hands an
/// extension) is the one of the libsqlite3 bodyspace calls: a host with SQLite built in has
/// its own, whose connections bodyspace must not touch.
bool is_linked_sqlite(int (*libversion_number)());

}  // namespace bodyspace::query
