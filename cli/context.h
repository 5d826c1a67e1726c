// What every subcommand shares: the global options and the lazily loaded body model.
#pragma once
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "body/makehuman.h"

namespace bodyspace::cli {

struct Context {
  std::optional<std::filesystem::path> data;  ///< --data
  bool quiet = false;                         ///< --quiet: no progress display

  /// The MakeHuman model from --data / $BODYSPACE_MAKEHUMAN_DATA / the default.
  body::MakeHuman& model();
  /// Where that data is, without loading it.
  body::DataLocation data_location() const;

 private:
  std::unique_ptr<body::MakeHuman> model_;
};

/// A subcommand: its name, one line of help, and the function that adds its options and
/// handler to the parent app.
struct Command {
  const char* name;
  const char* help;
  void (*attach)(CLI::App& sub, Context& ctx);
};

/// Adds a table's subcommands to `parent`, one of which must be given (`model`, `db`).
template <std::size_t N>
void attach_table(CLI::App& parent, const Command (&table)[N], Context& ctx) {
  parent.require_subcommand(1);
  for (const Command& c : table) c.attach(*parent.add_subcommand(c.name, c.help), ctx);
}

void attach_template(CLI::App& sub, Context& ctx);
void attach_makehuman(CLI::App& sub, Context& ctx);
void attach_mesh(CLI::App& sub, Context& ctx);
void attach_render(CLI::App& sub, Context& ctx);
void attach_scan_sim(CLI::App& sub, Context& ctx);
void attach_score(CLI::App& sub, Context& ctx);
void attach_measure(CLI::App& sub, Context& ctx);
void attach_sizes(CLI::App& sub, Context& ctx);
void attach_calibrate(CLI::App& sub, Context& ctx);
void attach_fit(CLI::App& sub, Context& ctx);
void attach_db(CLI::App& sub, Context& ctx);
void attach_register(CLI::App& sub, Context& ctx);
void attach_import(CLI::App& sub, Context& ctx);
void attach_populate(CLI::App& sub, Context& ctx);
void attach_slurm(CLI::App& sub, Context& ctx);
void attach_export(CLI::App& sub, Context& ctx);
void attach_model(CLI::App& sub, Context& ctx);
void attach_query(CLI::App& sub, Context& ctx);
void attach_skeleton(CLI::App& sub, Context& ctx);
void attach_repose(CLI::App& sub, Context& ctx);
void attach_convert(CLI::App& sub, Context& ctx);
void attach_texture_transfer(CLI::App& sub, Context& ctx);

}  // namespace bodyspace::cli
