// bodyspace makehuman --count N --seed S --out DIR [--sex F|M|mixed] [--age MIN,MAX] [--pose-deg D]
#include <iostream>

#include "body/population.h"
#include "common/errors.h"
#include "common/progress.h"
#include "common/table.h"
#include "context.h"

namespace bodyspace::cli {

void attach_makehuman(CLI::App& sub, Context& ctx) {
  static body::PopulationOptions opt;
  static std::string out, sex = "mixed";
  static std::vector<double> age;
  static bool no_table = false;
  sub.add_option("--count,-n", opt.count, "How many bodies")->capture_default_str();
  sub.add_option("--seed", opt.seed, "Random seed (same seed, same files)")->capture_default_str();
  sub.add_option("--out,-o", out, "Output folder (bodies/<id>.ply, demographics.csv, population.json)")->required();
  sub.add_option("--sex", sex, "F, M or mixed")->check(CLI::IsMember({"F", "M", "mixed"}))->capture_default_str();
  sub.add_option("--age", age, "Age range in years, MIN,MAX (default 18,80)")->delimiter(',')->expected(2);
  sub.add_option("--pose-deg", opt.pose_deg, "Small random pose changes up to D degrees per joint (linear blend skinning)")
      ->capture_default_str();
  sub.add_option("--threads", opt.threads, "Worker threads (0: one per core)")->capture_default_str();
  sub.add_flag("--no-table", no_table, "Do not print the demographics table");
  sub.callback([&ctx] {
    opt.sex = sex == "F" ? body::SexChoice::female : sex == "M" ? body::SexChoice::male : body::SexChoice::mixed;
    if (!age.empty()) {
      opt.age_min = age[0];
      opt.age_max = age[1];
    }
    opt.validate();
    body::MakeHuman& model = ctx.model();
    Progress progress("makehuman", opt.count, !ctx.quiet);
    const auto people = body::generate_population(model, opt, out, [&] { progress.tick(); });
    progress.finish();
    if (ctx.quiet) return;
    if (!no_table) {
      TextTable table({"id", "sex", "age_years", "height_m", "weight_kg", "bsa_m2", "volume_l", "african", "asian", "caucasian"});
      for (const auto& p : people)
        table.add_row({p.id, std::string(1, p.sex), fixed(p.age_years, 1), fixed(p.measured.stature_m, 3),
                       fixed(p.measured.mosteller_weight_kg, 1), fixed(p.measured.surface_area_m2, 3),
                       fixed(p.measured.volume_m3 * 1000.0, 1), fixed(p.macro.african, 2), fixed(p.macro.asian, 2),
                       fixed(p.macro.caucasian, 2)});
      std::cout << table.render() << "\n";
    }
    TextTable summary({"sex", "count", "height_min", "height_median", "height_max", "weight_min", "weight_median", "weight_max"});
    for (const auto& s : body::summarise(people))
      summary.add_row({std::string(1, s.sex), std::to_string(s.count), fixed(s.stature_min, 3), fixed(s.stature_median, 3),
                       fixed(s.stature_max, 3), fixed(s.weight_min, 1), fixed(s.weight_median, 1), fixed(s.weight_max, 1)});
    std::cout << summary.render();
    std::cout << "wrote " << people.size() << " bodies to " << out << "/bodies, demographics to " << out << "/demographics.csv\n";
  });
}

}  // namespace bodyspace::cli
