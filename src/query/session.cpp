#include "query/session.h"

#include "query/session_impl.h"

namespace bodyspace::query {

Session::Session(const std::filesystem::path& database, SessionOptions options)
    : impl_(std::make_unique<Impl>(database, std::move(options))) {}
Session::~Session() = default;

const std::filesystem::path& Session::path() const { return impl_->db.path(); }
const SessionOptions& Session::options() const { return impl_->options; }

void Session::run(const Source& source, std::size_t begin, std::size_t end, ResultSink& sink) {
  const ParsedStatement ps = parse_statement(source, begin, end);
  impl_->start_clock();
  if (ps.explain) return impl_->explain(ps, source, sink);
  switch (ps.kind) {
    case ParsedStatement::sql: return impl_->run_sql(ps.text, source, ps.begin, sink);
    case ParsedStatement::create_model: return impl_->create_model(ps.create, source, ps.begin, sink, false);
    case ParsedStatement::drop_model: return impl_->drop_model(ps.drop, source, sink, false);
    case ParsedStatement::export_bodies: return impl_->export_bodies(ps.exported, source, ps.begin, sink, false);
  }
}

void Session::Impl::explain(const ParsedStatement& ps, const Source& src, ResultSink& sink) {
  switch (ps.kind) {
    case ParsedStatement::sql: {
      std::vector<std::vector<std::string>> rows = {{"SQL: " + ps.text.sql().substr(ps.text.sql().find_first_not_of(" \t\n"))}};
      for (auto& r : query_plan(ps.text, src, ps.begin)) rows.push_back(std::move(r));
      return emit_plan(sink, rows);
    }
    case ParsedStatement::create_model: return create_model(ps.create, src, ps.begin, sink, true);
    case ParsedStatement::drop_model: return drop_model(ps.drop, src, sink, true);
    case ParsedStatement::export_bodies: return export_bodies(ps.exported, src, ps.begin, sink, true);
  }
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
           "-- CREATE TEMP VIEW bodies AS SELECT b.*, <the fit's body> AS mesh FROM main.bodies b ...;\n";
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
