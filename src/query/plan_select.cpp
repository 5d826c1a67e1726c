// The plan of an SQL statement that reads: SQLite's own, under the session's sandbox.
#include "query/session_impl.h"

namespace bodyspace::query {
namespace {

class SelectPlan : public SessionPlan {
 public:
  SelectPlan(Session::Impl& s, const SqlText& sql, const Source& src, std::size_t at)
      : SessionPlan(s, src, at), sql_(sql) {}

  // SQLite's plan is asked for only when described: a plain SELECT does not pay for it.
  std::vector<std::string> describe() const override { return s_.described_sql("SQL: ", sql_, src_, at_); }

  void execute(ResultSink& sink) override { s_.run_sql(sql_, src_, at_, sink); }

 private:
  const SqlText& sql_;
};

}  // namespace

std::unique_ptr<Plan> plan_select(Session::Impl& s, const SqlText& sql, const Source& src, std::size_t at) {
  return std::make_unique<SelectPlan>(s, sql, src, at);
}

}  // namespace bodyspace::query
