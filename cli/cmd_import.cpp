// bodyspace import DB --manifest FILE.csv [--jobs N] [--model NAME [--sigma-mm S] | --prior none|makehuman] [--shard I/N]
#include <iostream>
#include <optional>

#include "common/errors.h"
#include "common/table.h"
#include "context.h"
#include "store/database.h"
#include "app/import.h"
#include "app/template_record.h"

namespace bodyspace::cli {

void attach_import(CLI::App& sub, Context& ctx) {
  static std::string path, manifest, model, shard, models_from;
  static double sigma_mm = 5;
  static int jobs = 1;
  static bool create = false;
  sub.add_option("DB", path, "The database (created when missing, with --create)")->required();
  sub.add_option("--manifest", manifest, "CSV: subject,sex,age_years,height_m,weight_kg[,ethnicity], fitted or scan[+markers][,model], more columns = attributes")
      ->required()
      ->check(CLI::ExistingFile);
  sub.add_option("--jobs,-j", jobs, "Rows read and fitted in parallel")->check(CLI::Range(1, 256))->capture_default_str();
  sub.add_option("--shard", shard,
                 "Only shard I of N (1-based): a contiguous run of the manifest's rows, the same on every rerun (one Slurm array task each)");
  sub.add_flag("--create", create, "Create the database if it does not exist");
  sub.add_option("--model", model,
                 "Fit the scans with this stored model: the registration's prior with markers, the markerless search without");
  sub.add_option("--models-from", models_from, "Read --model (and the manifest's models) from this database, read-only (a shard on a cluster node)")
      ->check(CLI::ExistingFile);
  static std::string prior = "none";
  sub.add_option("--prior", prior,
                 "makehuman: scan rows with markers are first fitted in MakeHuman's shape space of the row's sex, then registered from "
                 "that body (as fit --prior makehuman); none: from the template")
      ->check(CLI::IsMember({"none", "makehuman"}))
      ->capture_default_str();
  CLI::Option* sigma = sub.add_option("--sigma-mm", sigma_mm, "The markers' noise, for fits with a model")->capture_default_str();
  sub.callback([&ctx, sigma] {
    if (model.empty() && sigma->count() > 0) throw_usage("--sigma-mm is for fits with a model; give --model too");
    if (prior == "makehuman" && !model.empty())
      throw_usage("--prior makehuman is for scans fitted from the template; --model fits them with a stored model: choose one");
    if (create && !store::is_bodyspace_database(path)) store::create_database(path);
    store::Connection db = store::open_database(path, true);
    std::optional<store::Connection> model_db;
    app::ImportOptions o;
    if (!models_from.empty()) o.models_from = &model_db.emplace(store::open_database(models_from, false));
    o.jobs = jobs;
    o.progress = !ctx.quiet;
    o.model = model;
    o.makehuman_prior = prior == "makehuman";
    o.makehuman = &ctx.model();
    o.marker_sigma_m = sigma_mm / 1000;
    if (!shard.empty()) o.shard = store::parse_shard(shard);
    const app::ImportSummary s = app::import_manifest(db, manifest, app::makehuman_template_record(ctx.model()), o);
    for (const auto& f : s.failures)
      std::cerr << manifest << ":" << f.line << ": " << (f.subject.empty() ? "" : "subject '" + f.subject + "': ") << f.reason << "\n";
    if (o.shard)
      std::cout << "shard " << o.shard->index << "/" << o.shard->count << ": manifest rows " << s.first_row + 1 << "-" << s.last_row
                << " (" << s.last_row - s.first_row << " of them)\n";
    std::cout << "imported " << s.imported << ", skipped " << s.skipped << " (already there), failed " << s.failed << " in "
              << fixed(s.seconds, 2) << " s\n";
    if (s.failed) throw Error(ErrorKind::input, manifest + ": " + std::to_string(s.failed) + " row(s) failed (listed above)");
  });
}

}  // namespace bodyspace::cli
