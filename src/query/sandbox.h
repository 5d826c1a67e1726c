// What a query session may do on its connection: reads only (an authorizer that refuses
// writes, ATTACH, pragmas that set, load_extension, and says why), and a time limit per
// statement (SQLite's progress handler between VM steps, and a clock that long work inside
// a function, such as a fit, polls).
#pragma once
#include <chrono>
#include <string>

struct sqlite3;

namespace bodyspace::query {

class Sandbox {
 public:
  /// Installs the authorizer and the progress handler on `db`; the Sandbox must outlive
  /// the connection's use. `max_seconds` <= 0: no time limit.
  Sandbox(sqlite3* db, double max_seconds);
  Sandbox(const Sandbox&) = delete;
  Sandbox& operator=(const Sandbox&) = delete;

  /// A statement starts: its clock, and the authorizer's last refusal forgotten.
  void start_statement();
  /// Whether the running statement is past its time limit (and remembers that it was).
  bool past_deadline();
  bool timed_out() const { return timed_out_; }
  double max_seconds() const { return max_seconds_; }
  /// Why the authorizer refused the last statement it refused ("" when it did not).
  const std::string& denied() const { return denied_; }
  void clear_denied() { denied_.clear(); }

 private:
  static int authorize(void* self, int action, const char* a, const char* b, const char*, const char*);
  static int progress(void* self);

  double max_seconds_;
  std::chrono::steady_clock::time_point deadline_{};
  bool limited_ = false, timed_out_ = false;
  std::string denied_;
};

}  // namespace bodyspace::query
