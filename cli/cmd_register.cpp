// bodyspace db register DB [--rounds N] [--components K] [--until-mm D] [--jobs J] [--json]
// bodyspace db register DB --show [--json] | --abandon
#include <iostream>

#include <nlohmann/json.hpp>

#include "app/coregistration.h"
#include "common/errors.h"
#include "common/table.h"
#include "context.h"
#include "store/database.h"

namespace bodyspace::cli {
namespace {

std::string sex_models(const app::RoundReport& r, double app::RoundModel::*field, int digits) {
  std::string out;
  for (const auto& [sex, m] : r.models) out += (out.empty() ? "" : " ") + std::string(1, sex) + " " + fixed(m.*field, digits);
  return out.empty() ? "-" : out;
}

void print_rounds(const std::vector<app::RoundReport>& rounds) {
  TextTable t({"round", "subjects", "refitted (now)", "movement mean / max (mm)", "kept variance at k (%)", "spread (mm)",
               "generalisation (mm)", "area distortion p99 (before)", "state"});
  for (const app::RoundReport& r : rounds) {
    std::string kept;
    for (const auto& [sex, m] : r.models) kept += (kept.empty() ? "" : " ") + std::string(1, sex) + " " + fixed(100 * m.variance_explained, 1);
    t.add_row({std::to_string(r.round) + " (k " + std::to_string(r.components) + ")", std::to_string(r.subjects), std::to_string(r.refitted) + " (" + std::to_string(r.refitted_now) + ")",
               fixed(r.movement_mean_mm, 2) + " / " + fixed(r.movement_max_mm, 2), kept.empty() ? "-" : kept,
               sex_models(r, &app::RoundModel::spread_mm, 2), sex_models(r, &app::RoundModel::generalisation_mm, 2),
               fixed(r.area_distortion, 2) + "x (" + fixed(r.area_distortion_before, 2) + "x)", r.finished ? "finished" : r.abandoned ? "abandoned" : "unfinished"});
  }
  std::cout << t.render();
  std::cout << "movement: each fit's mean vertex distance from the one before the round; kept variance, spread (the fits' RMS "
               "distance from their mean) and generalisation (a fit left out, reconstructed by the others' k components) are of "
               "the fits the round's model was built from, per sex; area distortion: the factor by which the 99th-percentile "
               "triangle's share of the surface differs from the template's, in the worst fit\n";
}

// `ran`: the rounds this run ran (with what it did now), or the stored ones (--show).
nlohmann::json rounds_json(const std::vector<app::RoundReport>& rounds, bool ran) {
  nlohmann::json out = nlohmann::json::array();
  for (const app::RoundReport& r : rounds) {
    nlohmann::json j = nlohmann::json::parse(r.json());
    if (!ran) {
      out.push_back(j);
      continue;
    }
    j["refitted_now"] = r.refitted_now;
    j["seconds"] = r.seconds;
    nlohmann::json failures = nlohmann::json::array();
    for (const auto& f : r.failures) failures.push_back({{"subject", f.subject}, {"reason", f.reason}});
    j["failures"] = failures;
    out.push_back(j);
  }
  return out;
}

}  // namespace

void attach_register(CLI::App& sub, Context& ctx) {
  static std::string path;
  static app::CoregistrationOptions o;
  static bool json = false, show = false, abandon = false;
  sub.add_option("DB", path, "The database whose scanned subjects are refitted")->required();
  sub.add_option("--rounds", o.rounds, "Rounds to run now, at most (one left unfinished by a killed run counts)")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  sub.add_option("--components,-k", o.components, "Components of each round's model of each sex")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  sub.add_option("--until-mm", o.until_mm, "Stop once a round moves the fits less than this (mean vertex distance, mm)")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
  sub.add_option("--jobs,-j", o.jobs, "Scans refitted in parallel")->check(CLI::Range(1, 256))->capture_default_str();
  sub.add_flag("--show", show, "The rounds stored: their reports; runs nothing");
  sub.add_flag("--abandon", abandon,
               "Close the unfinished round with the refits it has (when it cannot be finished: its model was dropped); runs nothing");
  sub.add_flag("--json", json, "Print JSON");
  sub.callback([&ctx] {
    if (show && abandon) throw_usage("--show changes nothing; --abandon closes a round: choose one");
    if (abandon) {
      store::Connection db = store::open_database(path, true);
      const int round = app::abandon_round(db);
      std::cout << path << ": round " << round << " abandoned with the refits it has; the next db register begins round " << round + 1 << "\n";
      return;
    }
    if (show) {
      const store::Connection db = store::open_database(path, false);
      const std::vector<app::RoundReport> rounds = app::stored_rounds(db);
      if (json) {
        std::cout << rounds_json(rounds, false).dump(2) << "\n";
      } else if (rounds.empty()) {
        std::cout << "no coregistration round in " << path << "\n";
      } else {
        print_rounds(rounds);
      }
      return;
    }
    store::Connection db = store::open_database(path, true);
    o.progress = !ctx.quiet;
    const app::CoregistrationSummary s = app::coregister(db, o);
    if (json) {
      std::cout << nlohmann::json{{"rounds", rounds_json(s.rounds, true)},
                                   {"converged", s.converged},
                                   {"stopped_because", s.stopped_because},
                                   {"notes", s.notes}}.dump(2)
                << "\n";
    } else {
      if (!s.rounds.empty()) print_rounds(s.rounds);
      for (const app::RoundReport& r : s.rounds)
        for (const auto& f : r.failures) std::cerr << path << ": round " << r.round << ": subject '" << f.subject << "': " << f.reason << "\n";
      for (const std::string& note : s.notes) std::cerr << path << ": " << note << "\n";
      std::cout << (s.converged ? "converged: " : "stopped: ") << s.stopped_because << "\n";
    }
    if (!s.rounds.empty() && !s.rounds.back().finished)
      throw Error(ErrorKind::input, path + ": round " + std::to_string(s.rounds.back().round) + " is unfinished (" +
                                        std::to_string(s.rounds.back().failures.size()) + " refits failed): rerun to finish it");
  });
}

}  // namespace bodyspace::cli
