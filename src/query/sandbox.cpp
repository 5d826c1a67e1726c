#include "query/sandbox.h"

#include <sqlite3.h>

#include <cstring>

namespace bodyspace::query {
namespace {
// Pragmas that only read, allowed without a value (or with one for the *_info / *_list ones).
const char* const kReadablePragmas[] = {
    "table_info",       "table_xinfo",   "table_list",     "index_list",     "index_info",  "index_xinfo",
    "foreign_key_list", "user_version",  "application_id", "schema_version", "page_count",  "page_size",
    "freelist_count",   "encoding",      "collation_list", "function_list",  "module_list", "pragma_list",
    "compile_options",  "database_list", "data_version"};
}  // namespace

Sandbox::Sandbox(sqlite3* db, double max_seconds) : max_seconds_(max_seconds) {
  sqlite3_set_authorizer(db, &authorize, this);
  sqlite3_progress_handler(db, 10000, &progress, this);
}

void Sandbox::start_statement() {
  timed_out_ = false;
  denied_.clear();
  limited_ = max_seconds_ > 0;
  if (limited_)
    deadline_ =
        std::chrono::steady_clock::now() + std::chrono::microseconds(static_cast<std::int64_t>(max_seconds_ * 1e6));
}

bool Sandbox::past_deadline() {
  if (limited_ && std::chrono::steady_clock::now() > deadline_) timed_out_ = true;
  return timed_out_;
}

int Sandbox::progress(void* user) { return static_cast<Sandbox*>(user)->past_deadline() ? 1 : 0; }

int Sandbox::authorize(void* user, int action, const char* a, const char* b, const char*, const char*) {
  auto* self = static_cast<Sandbox*>(user);
  switch (action) {
    case SQLITE_SELECT:
    case SQLITE_READ:
    case SQLITE_RECURSIVE:
      return SQLITE_OK;
    case SQLITE_FUNCTION:
      if (b && std::strcmp(b, "load_extension") == 0) {
        self->denied_ = "load_extension() is not allowed";
        return SQLITE_DENY;
      }
      return SQLITE_OK;
    case SQLITE_PRAGMA: {
      const std::string name = a ? a : "";
      for (const char* p : kReadablePragmas)
        if (name == p && (!b || std::strstr(name.c_str(), "info") || std::strstr(name.c_str(), "list")))
          return SQLITE_OK;
      self->denied_ = "PRAGMA " + name + (b ? " with a value" : "") +
                      " is not allowed (pragmas that read are: table_info, index_list, user_version, ...)";
      return SQLITE_DENY;
    }
    case SQLITE_ATTACH:
    case SQLITE_DETACH:
      self->denied_ = "ATTACH and DETACH are not allowed: a session queries one database";
      return SQLITE_DENY;
    default:
      // SQLite compiles the declaration of every table function it connects (json_each,
      // pragma_table_info, synthesize, ...) under the authorizer too, as an UPDATE of the
      // schema table; it writes nothing (the connection is read-only, and defensive).
      if (action == SQLITE_UPDATE && a &&
          (std::strcmp(a, "sqlite_master") == 0 || std::strcmp(a, "sqlite_temp_master") == 0))
        return SQLITE_OK;
      self->denied_ =
          "statements that change the database are not allowed here (only SELECT, and CREATE MODEL, DROP MODEL, "
          "EXPORT); "
          "bodies enter with `bodyspace import`";
      return SQLITE_DENY;
  }
}

}  // namespace bodyspace::query
