// The bodyspace query shell, in the manner of the sqlite3 shell: statements end with ';',
// dot commands (.tables, .models, .schema, .mode, .output, .timer, .help, .quit) control it,
// and on a terminal there is line editing and history (libedit).
#pragma once
#include <filesystem>
#include <fstream>
#include <ostream>

#include "query/output.h"
#include "query/session.h"

namespace bodyspace::query {

class Shell {
 public:
  Shell(Session& session, OutputFormat format, std::ostream& out, std::ostream& err);

  /// Exactly one statement (a command-line argument). \throw Error(query) when the text
  /// holds more than one, or the statement fails.
  void run_one(const Source& source);
  /// Every statement and dot command of a script, in order; stops at the first error, which
  /// it prints to `err`. Returns false then (or after .quit: true).
  bool run_script(const Source& source);
  /// Reads lines from the terminal until .quit or end of input; errors are printed and the
  /// shell goes on. `history`: the file that keeps the lines between sessions ("" for none).
  void interactive(const std::filesystem::path& history);

  OutputFormat format() const { return format_; }

 private:
  /// One dot command line. \throw Error(usage) for an unknown one or bad arguments.
  void dot_command(const std::string& line);
  void run_piece(const Source& source, std::size_t begin, std::size_t end);
  std::ostream& out() { return file_.is_open() ? static_cast<std::ostream&>(file_) : out_; }

  Session& session_;
  OutputFormat format_;
  std::ostream& out_;
  std::ostream& err_;
  std::ofstream file_;
  bool quit_ = false, timer_ = false;
};

}  // namespace bodyspace::query
