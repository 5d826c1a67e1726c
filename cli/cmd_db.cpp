// bodyspace db init|info|check|migrate|measure|merge|copy|landmarks|relocate-scans|register|schema
#include <algorithm>
#include <iostream>

#include <nlohmann/json.hpp>

#include "app/landmark_sets.h"
#include "app/measure.h"
#include "common/errors.h"
#include "common/table.h"
#include "context.h"
#include "store/database.h"
#include "store/inspect.h"
#include "store/landmark_sets.h"
#include "store/merge.h"
#include "store/scan_paths.h"

namespace bodyspace::cli {
namespace {
std::string megabytes(std::int64_t bytes) { return fixed(static_cast<double>(bytes) / (1024.0 * 1024.0), 2) + " MB"; }

// Each subcommand: its options (kept in statics, which CLI11 binds to) and its callback.
void attach_init(CLI::App& init, Context&) {
  static std::string path;
  init.add_option("DB", path, "The new .bodydb file")->required();
  init.callback([] {
    store::create_database(path);
    std::cout << "created " << path << " (schema version " << store::schema_version() << ")\n";
  });
}

void print_info(const store::DatabaseInfo& i) {
  auto line = [](const std::string& key, const std::string& value) {
    std::cout << key << std::string(16 - std::min<size_t>(15, key.size()), ' ') << value << "\n";
  };
  line("database", i.path);
  line("file size", megabytes(i.file_bytes));
  line("schema version", std::to_string(i.schema_version));
  for (const auto& name : i.template_names) line("template", name);
  line("subjects", std::to_string(i.subjects) + " (" + std::to_string(i.female) + " F, " + std::to_string(i.male) + " M)");
  line("scans", std::to_string(i.scans));
  line("fits", std::to_string(i.fits) + (i.fits ? " (" + fixed(i.fit_bytes_mean / 1024, 1) + " KB each, max error " +
                                                      fixed(1000 * i.fit_max_error_m, 3) + " mm)"
                                                : std::string()));
  line("models", std::to_string(i.models));
}

void attach_info(CLI::App& info, Context&) {
  static std::string path;
  static bool json = false;
  info.add_option("DB", path, "The database")->required();
  info.add_flag("--json", json, "Print JSON");
  info.callback([] {
    const store::Connection c = store::open_database(path, false);
    const store::DatabaseInfo i = store::database_info(c);
    if (!json) return print_info(i);
    const nlohmann::ordered_json j = {{"path", i.path},         {"file_bytes", i.file_bytes},
                                      {"schema_version", i.schema_version},
                                      {"templates", i.templates}, {"subjects", i.subjects},
                                      {"female", i.female},       {"male", i.male},
                                      {"scans", i.scans},         {"fits", i.fits},
                                      {"models", i.models},       {"fit_bytes_mean", i.fit_bytes_mean},
                                      {"fit_max_error_m", i.fit_max_error_m}};
    std::cout << j.dump(2) << "\n";
  });
}

void attach_check(CLI::App& check, Context& ctx) {
  static std::string path;
  check.add_option("DB", path, "The database")->required();
  check.callback([&ctx] {
    const store::Connection c = store::open_database(path, false);
    const store::CheckReport r = store::check_database(c, !ctx.quiet);
    for (const auto& p : r.problems) std::cout << "problem: " << p << "\n";
    if (!r.problems.empty()) throw Error(ErrorKind::database, path + ": " + std::to_string(r.problems.size()) + " problem(s) found");
    std::cout << path << ": ok (" << r.fits_decoded << " fits decoded, " << r.models_loaded << " models loaded)\n";
    if (r.fits_unmeasured)
      std::cout << path << ": " << r.fits_unmeasured << " fits have no stored measurements (bodyspace db measure takes them)\n";
  });
}

void attach_migrate(CLI::App& migrate, Context& ctx) {
  static std::string path;
  migrate.add_option("DB", path, "The database")->required();
  migrate.callback([&ctx] {
    const int n = store::migrate_database(path);
    std::cout << path << ": " << (n ? "applied " + std::to_string(n) + " migration(s); " : std::string("already current; "))
              << "schema version " << store::schema_version() << "\n";
    // The fits stored before measurements were kept are measured now (and any a change left
    // without): what the migration to stored measurements needs besides its SQL.
    store::Connection c = store::open_database(path, true);
    app::MeasureOptions o;
    o.progress = !ctx.quiet;
    const app::MeasureSummary m = app::measure_fits(c, o);
    if (m.measured) std::cout << path << ": measured " << m.measured << " fits in " << fixed(m.seconds, 2) << " s\n";
  });
}

void attach_measure(CLI::App& measure, Context& ctx) {
  static std::string path;
  static bool all = false, skip_damaged = false;
  measure.add_option("DB", path, "The database")->required();
  measure.add_flag("--all", all, "Measure every fit again");
  measure.add_flag("--skip-damaged", skip_damaged, "Leave the fits whose stored bytes are damaged unmeasured, listing them");
  measure.callback([&ctx] {
    store::Connection c = store::open_database(path, true);
    app::MeasureOptions o;
    o.all = all;
    o.skip_damaged = skip_damaged;
    o.progress = !ctx.quiet;
    const app::MeasureSummary m = app::measure_fits(c, o);
    for (const auto& d : m.skipped) std::cerr << path << ": skipped damaged " << d.description() << "\n";
    std::cout << path << ": measured " << m.measured << " fits in " << fixed(m.seconds, 2) << " s"
              << (m.skipped.empty() ? "" : ", skipped " + std::to_string(m.skipped.size()) + " damaged") << "\n";
  });
}

void attach_merge(CLI::App& merge, Context& ctx) {
  static std::string out;
  static std::vector<std::string> inputs;
  merge.add_option("OUT", out, "The new merged database")->required();
  merge.add_option("IN", inputs, "Input databases")->required();
  merge.callback([&ctx] {
    const std::vector<std::filesystem::path> in(inputs.begin(), inputs.end());
    const store::MergeSummary s = store::merge_databases(out, in, !ctx.quiet);
    std::cout << "merged " << s.inputs << " database(s) into " << out << ": " << s.subjects << " subjects (" << s.shared_subjects
              << " in several inputs), " << s.fits << " fits, " << s.scans << " scans, " << s.templates << " template(s), " << s.models
              << " model(s)\n";
  });
}

void attach_copy(CLI::App& copy, Context&) {
  static std::string path, to;
  static bool replace = false;
  copy.add_option("DB", path, "The database (may be in use: the copy is one snapshot of it)")->required();
  copy.add_option("TO", to, "The copy")->required();
  copy.add_flag("--replace", replace, "Replace TO if it exists");
  copy.callback([] {
    store::copy_database(path, to, replace);
    std::cout << "copied " << path << " to " << to << "\n";
  });
}

void attach_landmarks(CLI::App& lms, Context&) {
  static std::string path, set_name, set_file;
  lms.require_subcommand(1);
  CLI::App* add = lms.add_subcommand("add", "Store a name,vertex[,description] CSV as a named set (replacing one of that name)");
  add->add_option("DB", path, "The database")->required();
  add->add_option("NAME", set_name, "The set's name (what --landmarks and landmarks => take)")->required();
  add->add_option("FILE", set_file, "name,vertex[,description] CSV")->required()->check(CLI::ExistingFile);
  add->callback([] {
    store::Connection c = store::open_database(path, true);
    const app::AddedLandmarkSet s = app::add_landmark_set(c, set_name, set_file);
    std::cout << path << ": landmark set '" << set_name << "' (" << s.landmarks << " landmarks of template '" << s.template_name << "')\n";
  });
  CLI::App* list = lms.add_subcommand("list", "The stored landmark sets");
  list->add_option("DB", path, "The database")->required();
  list->callback([] {
    const store::Connection c = store::open_database(path, false);
    for (const auto& [name, size] : store::list_landmark_sets(c)) std::cout << name << "\t" << size << " landmarks\n";
  });
}

void attach_relocate_scans(CLI::App& relocate, Context&) {
  static std::string path, from, to;
  relocate.add_option("DB", path, "The database")->required();
  relocate.add_option("FROM", from, "The folder the scans were imported from")->required();
  relocate.add_option("TO", to, "The folder they are in now")->required();
  relocate.callback([] {
    store::Connection c = store::open_database(path, true);
    const store::ScanRelocation r = store::relocate_scans(c, from, to);
    std::cout << path << ": " << r.relocated << " scan" << (r.relocated == 1 ? "" : "s") << " now under " << std::filesystem::absolute(to).lexically_normal().string()
              << " (each checked against the size and checksum of its import)\n";
  });
}

void attach_schema(CLI::App& schema, Context&) {
  schema.callback([] { std::cout << store::migrations_schema_text(); });
}

// The subcommands of `bodyspace db`, a row each (as ninja lists its tools).
const Command kDbCommands[] = {
    {"init", "Create an empty database with the current schema", attach_init},
    {"info", "Counts per table and per sex, file size, schema version", attach_info},
    {"check", "SQLite's integrity and foreign-key checks, every fit decoded and every model loaded", attach_check},
    {"migrate", "Bring an older database to the current schema (and measure its fits)", attach_migrate},
    {"measure", "Take and store the measurements of the fits that have none (or, with --all, of every fit)", attach_measure},
    {"merge", "Merge shard databases into a new one, atomically (ids renumbered)", attach_merge},
    {"copy", "A consistent copy of a database, complete or not there at all (e.g. scratch to a shared folder)", attach_copy},
    {"landmarks", "Landmark sets stored in the database (a lab's own marker names)", attach_landmarks},
    {"relocate-scans", "Point the scans imported from one folder at another they were moved to (each file checked first)",
     attach_relocate_scans},
    {"register", "Coregistration: rounds of a model of each sex built from the fits, every scan refitted with it, until they stop moving",
     attach_register},
    {"schema", "Print the schema the migrations produce (what schema/schema.sql holds)", attach_schema},
};
}  // namespace

void attach_db(CLI::App& db, Context& ctx) {
  attach_table(db, kDbCommands, ctx);
}

}  // namespace bodyspace::cli
