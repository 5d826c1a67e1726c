// bodyspace query DB ["STATEMENT"] [--file F] [--format table|csv|json] [limits]
#include <unistd.h>

#include <cstdlib>
#include <iostream>
#include <sstream>

#include "common/errors.h"
#include "common/file_util.h"
#include "context.h"
#include "query/shell.h"

namespace bodyspace::cli {

void attach_query(CLI::App& sub, Context& /*ctx*/) {
  static std::string path, statement, file, format, base;
  static double max_seconds = 300;
  static std::int64_t max_rows = 0, max_synthesize = 1000000;
  static int decode_threads = -1;
  sub.add_option("DB", path, "The database")->required();
  sub.add_option("STATEMENT", statement, "One statement to run (else: --file, or standard input; on a terminal, a shell)");
  sub.add_option("--file,-f", file, "Run the statements and dot commands of this file")->check(CLI::ExistingFile);
  sub.add_option("--format", format, "table, csv or json (default: table on a terminal, csv otherwise)")
      ->check(CLI::IsMember({"table", "csv", "json"}));
  sub.add_option("--max-seconds", max_seconds, "Time limit of one statement (0: none)")->capture_default_str();
  sub.add_option("--max-rows", max_rows, "Most rows one statement may give (0: no limit)")->capture_default_str();
  sub.add_option("--max-synthesize", max_synthesize, "Most bodies one synthesize() call may make")->capture_default_str();
  sub.add_option("--decode-threads", decode_threads,
                 "Threads that decode stored bodies ahead of a query that reads meshes (default: one fewer than the cores; 0: none)")
      ->check(CLI::Range(0, 64));
  sub.add_option("--base-dir", base, "Folder that relative file names in statements are in (default: the working folder)");
  sub.callback([] {
    query::SessionOptions o;
    o.max_seconds = max_seconds;
    o.max_rows = max_rows;
    o.max_synthesize = max_synthesize;
    if (decode_threads >= 0) o.decode_threads = decode_threads;
    if (!base.empty()) o.base_dir = base;
    query::Session session(path, o);
    const bool terminal_out = isatty(STDOUT_FILENO) != 0;
    const query::OutputFormat f = format.empty() ? (terminal_out ? query::OutputFormat::table : query::OutputFormat::csv)
                                                 : query::parse_output_format(format);
    query::Shell shell(session, f, std::cout, std::cerr);
    if (!statement.empty()) {
      if (!file.empty()) throw_usage("give a STATEMENT or --file, not both");
      shell.run_one(query::Source(statement, "<argument>"));
      return;
    }
    if (!file.empty()) {
      if (!shell.run_script(query::Source(read_file(file), file))) std::exit(1);
      return;
    }
    if (isatty(STDIN_FILENO)) {
      const char* home = std::getenv("HOME");
      shell.interactive(home ? std::filesystem::path(home) / ".bodyspace_history" : std::filesystem::path());
      return;
    }
    std::ostringstream in;
    in << std::cin.rdbuf();
    if (!shell.run_script(query::Source(in.str(), "<stdin>"))) std::exit(1);
  });
}

}  // namespace bodyspace::cli
