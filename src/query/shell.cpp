#include "query/shell.h"

#include <chrono>
#include <cstdio>
#include <sstream>

#include <editline/readline.h>
#include <sqlite3.h>

#include "common/errors.h"
#include "common/table.h"
#include "query/lexer.h"
#include "store/models.h"

namespace bodyspace::query {
namespace {

const char* const kHelp =
    "Statements end with ';'. Besides SQL over subjects, scans, fits, bodies and models:\n"
    "  CREATE [OR REPLACE] MODEL name [OPTIONS (components = N | variance = F, features = (expr, ...))] AS SELECT ...;\n"
    "  DROP MODEL [IF EXISTS] name;\n"
    "  EXPORT (SELECT ...) TO 'folder' [FORMAT ply|obj|drc] [OVERWRITE];\n"
    "  EXPLAIN statement;\n"
    "Functions: stature, surface_area, volume, weight_estimate, measure(mesh, 'waist_girth'), distance, morph,\n"
    "  pca_weight(mesh, 'model', i), vertex_count, mean_mesh (aggregate), cbrt.\n"
    "Table functions: synthesize('model', n [, seed] [, height_m => 1.7, ...]), edit('model', 'subject', height_m => 0.05),\n"
    "  fit_markers('model', 'markers.csv'), fit_scan('model', 'scan.ply' [, refine => 0]), components('model'),\n"
    "  measurements(mesh): every measurement of the set (name, value, kind, standard, description).\n"
    "Dot commands:\n"
    "  .tables             the tables, views and table functions\n"
    "  .models             the models\n"
    "  .schema [NAME]      the schema (of one table or view)\n"
    "  .mode table|csv|json  how results print\n"
    "  .output [FILE]      results to a file (no FILE: back to the terminal)\n"
    "  .timer on|off       print each statement's seconds\n"
    "  .help               this text\n"
    "  .quit               leave (also .exit, or end of input)\n"
    "docs/queries.md has worked examples.\n";

std::vector<std::string> words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

}  // namespace

Shell::Shell(Session& session, OutputFormat format, std::ostream& out, std::ostream& err)
    : session_(session), format_(format), out_(out), err_(err) {}

void Shell::run_piece(const Source& source, std::size_t begin, std::size_t end) {
  const auto t0 = std::chrono::steady_clock::now();
  auto sink = make_sink(format_, out());
  session_.run(source, begin, end, *sink);
  if (timer_) err_ << "(" << fixed(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 3) << " s)\n";
}

void Shell::run_one(const Source& source) {
  const auto pieces = split_script(source);
  if (pieces.empty()) throw_at(source, 0, "no statement");
  if (pieces.size() > 1)
    throw_at(source, pieces[1].begin, "only one statement in an argument (this is a second one); put several in a file, or pipe them in");
  if (pieces[0].kind == ScriptPiece::dot_command) return dot_command(source.text().substr(pieces[0].begin, pieces[0].end - pieces[0].begin));
  run_piece(source, pieces[0].begin, pieces[0].end);
}

bool Shell::run_script(const Source& source) {
  try {
    for (const auto& p : split_script(source)) {
      if (p.kind == ScriptPiece::dot_command) dot_command(source.text().substr(p.begin, p.end - p.begin));
      else run_piece(source, p.begin, p.end);
      if (quit_) return true;
    }
    return true;
  } catch (const Error& e) {
    err_ << "bodyspace: error: " << describe(e) << "\n";
    return false;
  }
}

void Shell::dot_command(const std::string& line) {
  const auto w = words(line);
  const std::string& cmd = w.at(0);
  auto sink = [&] { return make_sink(format_, out()); };
  if (cmd == ".quit" || cmd == ".exit") {
    quit_ = true;
  } else if (cmd == ".help") {
    out() << kHelp;
  } else if (cmd == ".tables") {
    for (const auto& t : session_.tables()) out() << t << "\n";
  } else if (cmd == ".models") {
    auto s = sink();
    s->begin({"model", "components", "members", "selection"});
    // Through a connection of its own: models may have changed in this session.
    const store::Connection db(session_.path(), store::Connection::Mode::read_only);
    for (const auto& m : store::list_models(db))
      s->row({{Cell::text, 0, 0, m.name}, {Cell::integer, m.components, 0, {}}, {Cell::integer, m.members, 0, {}},
              {Cell::text, 0, 0, m.selection}});
    s->end();
  } else if (cmd == ".schema") {
    out() << session_.schema(w.size() > 1 ? w[1] : "");
  } else if (cmd == ".mode") {
    if (w.size() != 2) throw_usage(".mode table|csv|json (now " + to_string(format_) + ")");
    format_ = parse_output_format(w[1]);
  } else if (cmd == ".output") {
    if (file_.is_open()) file_.close();
    if (w.size() > 1) {
      file_.open(w[1], std::ios::binary | std::ios::trunc);
      if (!file_) throw_usage(".output: cannot write " + w[1]);
    }
  } else if (cmd == ".timer") {
    if (w.size() != 2 || (w[1] != "on" && w[1] != "off")) throw_usage(".timer on|off");
    timer_ = w[1] == "on";
  } else {
    throw_usage("unknown command " + cmd + " (.help lists them)");
  }
}

void Shell::interactive(const std::filesystem::path& history) {
  if (!history.empty()) read_history(history.c_str());
  err_ << "bodyspace query on " << session_.path().string() << " — statements end with ';', .help for help, .quit to leave\n";
  std::string buffer;
  while (!quit_) {
    char* raw = readline(buffer.empty() ? "bodyspace> " : "      ...> ");
    if (!raw) break;
    std::string line = raw;
    std::free(raw);
    if (buffer.empty() && line.find_first_not_of(" \t") == std::string::npos) continue;
    buffer += line + "\n";
    const bool dot = buffer.find_first_not_of(" \t") != std::string::npos && buffer[buffer.find_first_not_of(" \t")] == '.';
    if (!dot && !sqlite3_complete(buffer.c_str())) continue;
    std::string text = buffer;
    buffer.clear();
    if (!text.empty() && text.back() == '\n') text.pop_back();
    add_history(text.c_str());
    try {
      const Source source(text, "<shell>");
      for (const auto& p : split_script(source)) {
        if (p.kind == ScriptPiece::dot_command) dot_command(source.text().substr(p.begin, p.end - p.begin));
        else run_piece(source, p.begin, p.end);
        if (quit_) break;
      }
    } catch (const Error& e) {
      err_ << "error: " << describe(e) << "\n";
    }
  }
  if (!history.empty()) write_history(history.c_str());
}

}  // namespace bodyspace::query
