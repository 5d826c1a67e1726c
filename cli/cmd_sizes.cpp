// bodyspace sizes DB [--bands 18,30,45,60,80] [--percentiles 5,50,95] [--only NAME,...]
//   [--calibrated] [--model M --count N --seed S] [--csv|--json] [--chart PNG]
#include <cmath>
#include <iostream>

#include <nlohmann/json.hpp>

#include "app/sizing.h"
#include "common/errors.h"
#include "common/image.h"
#include "common/table.h"
#include "context.h"
#include "render/sizing_chart.h"
#include "store/calibrations.h"
#include "store/database.h"

namespace bodyspace::cli {

void attach_sizes(CLI::App& sub, Context& /*ctx*/) {
  static std::string path, chart;
  static app::SizingOptions o;
  static bool csv = false, json = false;
  sub.add_option("DB", path, "The database")->required();
  sub.add_option("--bands", o.age_bands, "Age bands' edges, years")->delimiter(',')->capture_default_str();
  sub.add_option("--percentiles", o.percentiles, "Percentiles to give")->delimiter(',')->capture_default_str();
  sub.add_option("--only", o.measurements, "These measurements only (names or aliases; default: the whole set)")->delimiter(',');
  sub.add_flag("--calibrated", o.calibrated, "The stored measurements as calibrated (bodyspace calibrate; calibrated_bodies)");
  sub.add_option("--model", o.model, "A population synthesized from this model instead of the database's bodies");
  sub.add_option("--count", o.count, "How many people to synthesize (with --model)")->capture_default_str();
  sub.add_option("--seed", o.seed, "Their seed (with --model)")->capture_default_str();
  sub.add_flag("--csv", csv, "CSV, metres");
  sub.add_flag("--json", json, "JSON, metres");
  sub.add_option("--chart", chart, "Also draw the table: a panel a measurement, value against percentile, a line a group");
  sub.callback([] {
    if (csv && json) throw_usage("--csv and --json: choose one");
    if (o.count < 1 || o.count > 1000000) throw_usage("--count must be 1 to 1000000");
    const store::Connection db = store::open_database(path, false);
    const app::SizingTable t = app::sizing_table(db, o);
    if (o.calibrated && !store::load_calibration(db))
      std::cerr << "bodyspace sizes: no calibration in force in " << path << ": these are the stored measurements\n";
    if (!chart.empty()) write_png(render::sizing_chart(t), chart);
    auto pct = [](double p) { return "p" + fixed(p, std::floor(p) == p ? 0 : 1); };
    if (json) {
      nlohmann::json out = nlohmann::json::array();
      for (const auto& r : t.rows) {
        nlohmann::json row = {{"measurement", r.measurement}, {"sex", r.sex}, {"age", r.band}, {"people", r.people}};
        for (std::size_t p = 0; p < t.percentiles.size(); ++p)
          row[pct(t.percentiles[p])] = std::isfinite(r.values[p]) ? nlohmann::json(r.values[p]) : nlohmann::json(nullptr);
        out.push_back(row);
      }
      std::cout << out.dump(2) << "\n";
      return;
    }
    std::vector<std::string> header = {"measurement", "sex", "age", "people"};
    for (double p : t.percentiles) header.push_back(pct(p) + (csv ? "_m" : " (cm)"));
    if (csv) {
      for (std::size_t i = 0; i < header.size(); ++i) std::cout << (i ? "," : "") << header[i];
      std::cout << "\n";
    }
    TextTable table(header);
    for (const auto& r : t.rows) {
      std::vector<std::string> row = {r.measurement, r.sex, r.band, std::to_string(r.people)};
      for (double v : r.values) row.push_back(std::isfinite(v) ? (csv ? fixed(v, 4) : fixed(100 * v, 1)) : "");
      if (csv) {
        for (std::size_t i = 0; i < row.size(); ++i) std::cout << (i ? "," : "") << row[i];
        std::cout << "\n";
      } else {
        table.add_row(row);
      }
    }
    if (!csv) std::cout << table.render();
    if (!chart.empty() && !csv) std::cout << "wrote " << chart << "\n";
  });
}

}  // namespace bodyspace::cli
