#include "query/session.h"

#include "query/session_impl.h"

namespace bodyspace::query {

Session::Session(const std::filesystem::path& database, SessionOptions options)
    : impl_(std::make_unique<Impl>(database, std::move(options))) {}
Session::~Session() = default;

const std::filesystem::path& Session::path() const { return impl_->db.path(); }
const SessionOptions& Session::options() const { return impl_->options; }

// Parse -> plan -> execute: EXPLAIN is the plan described instead of executed.
void Session::run(const Source& source, std::size_t begin, std::size_t end, ResultSink& sink) {
  const ParsedStatement ps = parse_statement(source, begin, end);
  impl_->start_clock();
  const std::unique_ptr<Plan> plan = impl_->plan(ps, source);
  if (ps.explain) return emit_plan(sink, plan->describe());
  plan->execute(sink);
}

std::unique_ptr<Plan> Session::Impl::plan(const ParsedStatement& ps, const Source& src) {
  switch (ps.kind) {
    case ParsedStatement::sql: return plan_select(*this, ps.text, src, ps.begin);
    case ParsedStatement::create_model: return plan_create_model(*this, ps.create, src, ps.begin);
    case ParsedStatement::drop_model: return plan_drop_model(*this, ps.drop, src);
    case ParsedStatement::export_bodies: return plan_export(*this, ps.exported, src, ps.begin);
  }
  throw_internal("a statement of no known kind");
}

std::string Session::schema(const std::string& name) const {
  std::string out;
  store::Statement st = impl_->db.prepare(
      "SELECT sql FROM main.sqlite_schema WHERE sql IS NOT NULL AND (?1 = '' OR name = ?1) AND name NOT LIKE 'sqlite_%' "
      "ORDER BY CASE type WHEN 'table' THEN 0 WHEN 'index' THEN 1 ELSE 2 END, name");
  st.bind(1, name);
  while (st.step()) out += st.text(0) + ";\n";
  if (name.empty() || name == "bodies")
    out += "-- in bodyspace query, bodies also has a mesh column (the body, for the body functions):\n"
           "-- temp.bodies, a virtual table over main.bodies (its columns, then mesh BLOB) that decodes fits ahead;\n";
  return out;
}

std::vector<std::string> Session::tables() const {
  std::vector<std::string> out;
  store::Statement st = impl_->db.prepare("SELECT name FROM main.sqlite_schema WHERE type IN ('table', 'view') AND name NOT LIKE 'sqlite_%' ORDER BY name");
  while (st.step()) out.push_back(st.text(0));
  for (const auto& t : impl_->tables) out.push_back(t->signature());
  return out;
}

}  // namespace bodyspace::query
