// bodyspace populate DB --model M --count N [--seed S] [--features CSV] [--sex F|M] [--prefix P] [--resume]
#include <iostream>

#include "app/populate.h"
#include "common/errors.h"
#include "common/table.h"
#include "context.h"
#include "query/database_conditions.h"
#include "store/models.h"
#include "store/database.h"

namespace bodyspace::cli {

void attach_populate(CLI::App& sub, Context& ctx) {
  static std::string path, model, features, sex, prefix;
  static long count = 0;
  static std::uint64_t seed = 1;
  static double truncate = 3;
  static bool resume = false;
  sub.add_option("DB", path, "The database holding the model; the people are stored in it")->required();
  sub.add_option("--model", model, "The model to draw people from")->required();
  sub.add_option("--count,-n", count, "How many people (with --features: one a row of the CSV)")->check(CLI::Range(1L, 10'000'000L));
  sub.add_option("--seed", seed, "Random seed: the same seed, the same people")->capture_default_str();
  sub.add_option("--features", features,
                 "CSV, one person a row, of subject columns (sex, age_years, height_m, weight_kg, ethnicity, or attributes): each "
                 "body is drawn conditioned on the model's features at that row, and the row gives the subject's demographics")
      ->check(CLI::ExistingFile);
  sub.add_option("--sex", sex, "Every person's sex (needed when the model's members are of both sexes and no CSV gives it)")
      ->check(CLI::IsMember({"F", "M"}));
  sub.add_option("--prefix", prefix, "Subject ids are PREFIX000001, ... (default MODEL-sSEED-)");
  sub.add_option("--truncate", truncate, "Redraw weights beyond this many standard deviations (0: never)")->capture_default_str();
  sub.add_flag("--resume", resume, "Finish a run that was stopped: skip the people already stored");
  sub.callback([&ctx] {
    if (count == 0 && features.empty()) throw_usage("give --count, or --features with a CSV of people");
    store::Connection db = store::open_database(path, true);
    const query::DatabaseConditions conditions(path);
    app::PopulateOptions o;
    o.model = model;
    o.count = count;
    o.seed = seed;
    o.truncate_sigma = truncate;
    std::optional<app::People> people;
    if (!features.empty()) {
      people = app::read_people_csv(features);
      o.people = &*people;
    }
    if (!sex.empty()) o.sex = sex[0];
    o.prefix = prefix;
    o.resume = resume;
    o.progress = !ctx.quiet;
    const app::PopulateSummary s = app::populate(db, o, &conditions);
    std::cout << "populated " << s.created << " people from model '" << model << "'";
    if (s.created > 0) std::cout << " (" << s.first_id << " to " << s.last_id << ")";
    if (s.skipped > 0) std::cout << ", skipped " << s.skipped << " already there";
    std::cout << " in " << fixed(s.seconds, 2) << " s\n";
  });
}

}  // namespace bodyspace::cli
