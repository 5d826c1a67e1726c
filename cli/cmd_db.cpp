// bodyspace db init|info|check|migrate|measure|merge|copy|landmarks|schema
#include <unistd.h>

#include <iostream>

#include <nlohmann/json.hpp>

#include <algorithm>

#include "app/measure.h"
#include "common/errors.h"
#include "common/table.h"
#include "context.h"
#include "store/database.h"
#include "store/landmark_sets.h"
#include "store/catalogue.h"
#include "body/landmarks.h"
#include "common/file_util.h"
#include "store/inspect.h"
#include "store/merge.h"

namespace bodyspace::cli {
namespace {
std::string megabytes(std::int64_t bytes) { return fixed(static_cast<double>(bytes) / (1024.0 * 1024.0), 2) + " MB"; }
}  // namespace

void attach_db(CLI::App& db, Context& ctx) {
  db.require_subcommand(1);
  static std::string path;

  CLI::App* init = db.add_subcommand("init", "Create an empty database with the current schema");
  init->add_option("DB", path, "The new .bodydb file")->required();
  init->callback([] {
    store::create_database(path);
    std::cout << "created " << path << " (schema version " << store::schema_version() << ")\n";
  });

  CLI::App* info = db.add_subcommand("info", "Counts per table and per sex, file size, schema version");
  static bool info_json = false;
  info->add_option("DB", path, "The database")->required();
  info->add_flag("--json", info_json, "Print JSON");
  info->callback([] {
    const store::Connection c = store::open_database(path, false);
    const store::DatabaseInfo i = store::database_info(c);
    if (info_json) {
      nlohmann::ordered_json j = {{"path", i.path}, {"file_bytes", i.file_bytes}, {"schema_version", i.schema_version},
                                  {"templates", i.templates}, {"subjects", i.subjects}, {"female", i.female}, {"male", i.male},
                                  {"scans", i.scans}, {"fits", i.fits}, {"models", i.models},
                                  {"fit_bytes_mean", i.fit_bytes_mean}, {"fit_max_error_m", i.fit_max_error_m}};
      std::cout << j.dump(2) << "\n";
      return;
    }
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
  });

  CLI::App* check = db.add_subcommand("check", "SQLite's integrity and foreign-key checks, every fit decoded and every model loaded");
  check->add_option("DB", path, "The database")->required();
  check->callback([&ctx] {
    const store::Connection c = store::open_database(path, false);
    const store::CheckReport r = store::check_database(c, !ctx.quiet);
    for (const auto& p : r.problems) std::cout << "problem: " << p << "\n";
    if (!r.problems.empty())
      throw Error(ErrorKind::database, path + ": " + std::to_string(r.problems.size()) + " problem(s) found");
    std::cout << path << ": ok (" << r.fits_decoded << " fits decoded, " << r.models_loaded << " models loaded)\n";
    if (r.fits_unmeasured)
      std::cout << path << ": " << r.fits_unmeasured << " fits have no stored measurements (bodyspace db measure takes them)\n";
  });

  CLI::App* migrate = db.add_subcommand("migrate", "Bring an older database to the current schema (and measure its fits)");
  migrate->add_option("DB", path, "The database")->required();
  migrate->callback([&ctx] {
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

  CLI::App* measure = db.add_subcommand("measure", "Take and store the measurements of the fits that have none (or, with --all, of every fit)");
  static bool measure_all = false, measure_skip = false;
  measure->add_option("DB", path, "The database")->required();
  measure->add_flag("--all", measure_all, "Measure every fit again");
  measure->add_flag("--skip-damaged", measure_skip, "Leave the fits whose stored bytes are damaged unmeasured, listing them");
  measure->callback([&ctx] {
    store::Connection c = store::open_database(path, true);
    app::MeasureOptions o;
    o.all = measure_all;
    o.skip_damaged = measure_skip;
    o.progress = !ctx.quiet;
    const app::MeasureSummary m = app::measure_fits(c, o);
    for (const auto& d : m.skipped) std::cerr << path << ": skipped damaged " << d.description() << "\n";
    std::cout << path << ": measured " << m.measured << " fits in " << fixed(m.seconds, 2) << " s"
              << (m.skipped.empty() ? "" : ", skipped " + std::to_string(m.skipped.size()) + " damaged") << "\n";
  });

  CLI::App* merge = db.add_subcommand("merge", "Merge shard databases into a new one, atomically (ids renumbered)");
  static std::string out;
  static std::vector<std::string> inputs;
  merge->add_option("OUT", out, "The new merged database")->required();
  merge->add_option("IN", inputs, "Input databases")->required();
  merge->callback([&ctx] {
    std::vector<std::filesystem::path> in(inputs.begin(), inputs.end());
    const store::MergeSummary s = store::merge_databases(out, in, !ctx.quiet);
    std::cout << "merged " << s.inputs << " database(s) into " << out << ": " << s.subjects << " subjects ("
              << s.shared_subjects << " in several inputs), " << s.fits << " fits, " << s.scans << " scans, " << s.templates
              << " template(s), " << s.models << " model(s)\n";
  });

  CLI::App* copy = db.add_subcommand("copy", "A consistent copy of a database, complete or not there at all (e.g. scratch to a shared folder)");
  static std::string copy_to;
  static bool copy_replace = false;
  copy->add_option("DB", path, "The database (may be in use: the copy is one snapshot of it)")->required();
  copy->add_option("TO", copy_to, "The copy")->required();
  copy->add_flag("--replace", copy_replace, "Replace TO if it exists");
  copy->callback([] {
    store::copy_database(path, copy_to, copy_replace);
    std::cout << "copied " << path << " to " << copy_to << "\n";
  });

  CLI::App* lms = db.add_subcommand("landmarks", "Landmark sets stored in the database (a lab's own marker names)");
  lms->require_subcommand(1);
  CLI::App* lm_add = lms->add_subcommand("add", "Store a name,vertex[,description] CSV as a named set (replacing one of that name)");
  static std::string set_name, set_file;
  lm_add->add_option("DB", path, "The database")->required();
  lm_add->add_option("NAME", set_name, "The set's name (what --landmarks and landmarks => take)")->required();
  lm_add->add_option("FILE", set_file, "name,vertex[,description] CSV")->required()->check(CLI::ExistingFile);
  lm_add->callback([] {
    store::Connection c = store::open_database(path, true);
    const std::vector<std::int64_t> templates = store::template_ids(c);
    if (templates.size() != 1) throw_usage(path + ": landmark sets need a database with one template, it has " + std::to_string(templates.size()));
    const store::TemplateRecord t = store::load_template(c, templates[0]);
    const auto set = body::parse_landmarks(read_file(set_file), set_file, static_cast<int>(t.rest_positions.rows()));
    store::save_landmark_set(c, set_name, t.id, set);
    std::cout << path << ": landmark set '" << set_name << "' (" << set.size() << " landmarks of template '" << t.name << "')\n";
  });
  CLI::App* lm_list = lms->add_subcommand("list", "The stored landmark sets");
  lm_list->add_option("DB", path, "The database")->required();
  lm_list->callback([] {
    const store::Connection c = store::open_database(path, false);
    for (const auto& [name, size] : store::list_landmark_sets(c)) std::cout << name << "\t" << size << " landmarks\n";
  });

  CLI::App* schema = db.add_subcommand("schema", "Print the schema the migrations produce (what schema/schema.sql holds)");
  schema->callback([] {
    const std::filesystem::path tmp = std::filesystem::temp_directory_path() / ("bodyspace-schema-" + std::to_string(::getpid()) + ".bodydb");
    std::string text;
    {
      const store::Connection c = store::create_database(tmp);
      text = store::schema_text(c);
    }
    std::error_code ec;
    for (const char* s : {"", "-wal", "-shm"}) std::filesystem::remove(tmp.string() + s, ec);
    std::cout << text;
  });
}

}  // namespace bodyspace::cli
