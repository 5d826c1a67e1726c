// The plan of an SQL statement that reads: SQLite's own, under the session's sandbox.
#include "query/session_impl.h"

namespace bodyspace::query {
namespace {

class SelectPlan : public Plan {
 public:
  SelectPlan(Session::Impl& s, const SqlText& sql, const Source& src, std::size_t at)
      : s_(s), sql_(sql), src_(src), at_(at) {}

  std::vector<std::string> describe() const override {
    std::vector<std::string> rows = {"SQL: " + sql_.sql().substr(sql_.sql().find_first_not_of(" \t\n"))};
    for (auto& r : s_.query_plan(sql_, src_, at_)) rows.push_back(std::move(r));
    return rows;
  }

  void execute(ResultSink& sink) override { s_.run_sql(sql_, src_, at_, sink); }

 private:
  Session::Impl& s_;
  const SqlText& sql_;
  const Source& src_;
  std::size_t at_;
};

}  // namespace

std::unique_ptr<Plan> plan_select(Session::Impl& s, const SqlText& sql, const Source& src, std::size_t at) {
  return std::make_unique<SelectPlan>(s, sql, src, at);
}

}  // namespace bodyspace::query
