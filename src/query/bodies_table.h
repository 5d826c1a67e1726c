// `bodies` as a query session sees it: the database's `bodies` view plus a `mesh` column
// (the subject's latest fit, for the body functions), as a virtual table of the session's
// connection (temp.bodies, so the file itself stays an ordinary database whose `bodies` view
// the sqlite3 shell reads).
//
// Why a virtual table rather than a view: it reads its rows itself, from main.bodies, so it
// can read ahead. When a statement uses `mesh`, the table keeps a few rows in hand and queues
// their fits with DecodeAhead, which decodes them on the other cores while the query thread
// evaluates the current row; without `mesh` it passes rows straight through. Constraints
// SQLite offers (=, <, >=, IS NULL, ...) go into the inner statement's WHERE, so main.bodies'
// indexes (stature_m, waist_girth_m, subject_id, ...) serve as they did for the view; SQLite
// still checks each constraint itself.
#pragma once
#include <string>

struct sqlite3;

namespace bodyspace::query {

class BodyContext;

/// Creates temp.bodies on `db` (which must have main.bodies and main.fits); `context` (its
/// templates, codecs and DecodeAhead) must outlive the connection's use.
/// \throw Error(database) when the table cannot be made.
void create_bodies_table(sqlite3* db, BodyContext& context);

/// For EXPLAIN: the statement over main.bodies that the table runs for a plan step SQLite
/// describes as `detail` ("SCAN bodies VIRTUAL TABLE INDEX 1:...", from EXPLAIN QUERY PLAN),
/// or "" when the step is not a scan of this table. Its parameters are the constraints' values.
std::string bodies_table_statement(sqlite3* db, const std::string& detail);

}  // namespace bodyspace::query
