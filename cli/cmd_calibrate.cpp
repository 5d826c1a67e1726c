// bodyspace calibrate DB --reference FILE [--hold-out F] [--seed S] [--dry-run] [--json]
// bodyspace calibrate DB --show | --clear
#include <algorithm>
#include <cmath>
#include <iostream>

#include <nlohmann/json.hpp>

#include "anthropometry/stored_measurements.h"
#include "app/calibration.h"
#include "common/errors.h"
#include "common/table.h"
#include "context.h"
#include "store/calibrations.h"
#include "store/database.h"

namespace bodyspace::cli {
namespace {

// Millimetres; a value that rounds to zero is "0.0", not "-0.0".
std::string mm(double m, int digits = 1) {
  const std::string s = fixed(1000 * m, digits);
  return s.find_first_not_of("-0.") == std::string::npos ? s.substr(s[0] == '-' ? 1 : 0) : s;
}

// "+1.2 ± 0.8": a mean difference with its 95 % interval.
std::string interval(const anthropometry::Agreement& a) {
  const std::string mean = mm(a.mean_m);
  return (mean[0] == '-' ? "" : "+") + mean + " ± " + mm(a.ci95_half_m);
}

// "+1.2 ± 0.8 yes": a mean difference with its 95 % interval and ISO 20685-1's verdict.
std::string verdict(const std::optional<anthropometry::Agreement>& a, double allowance) {
  if (!a) return "-";
  return interval(*a) + (a->within(allowance) ? " pass" : " FAIL");
}

void print_report(const app::CalibrationReport& r) {
  TextTable t({"measurement", "ISO class", "allowance (mm)", "people", "bias ± 95 % (mm)", "held out, before", "held out, calibrated"});
  int before = 0, after = 0, judged = 0;
  for (const auto& m : r.measurements) {
    t.add_row({m.name, std::string(anthropometry::to_string(m.iso)), "±" + mm(m.allowance_m, 0), std::to_string(m.calibration.people),
               interval(m.calibration) + (m.applied ? "" : " (not applied)"), verdict(m.held_out_before, m.allowance_m), verdict(m.held_out_after, m.allowance_m)});
    if (m.held_out_after) {
      ++judged;
      before += m.held_out_before->within(m.allowance_m);
      after += m.held_out_after->within(m.allowance_m);
    }
  }
  std::cout << t.render();
  std::cout << r.people << " people measured both ways: biases from " << r.calibration_people << ", judged on " << r.held_out_people
            << " held out (mean difference ± its 95 % interval, stored minus reference, and whether that interval lies within "
               "ISO 20685-1's allowance); a bias whose interval includes zero is not applied\n";
  if (!judged)
    std::cout << "ISO 20685-1: no measurement has 2 held-out people to judge (--hold-out " << fixed(100.0 * r.held_out_people / std::max(1, r.people), 0)
              << " % of " << r.people << ")\n";
  else
    std::cout << "ISO 20685-1 on the held-out people: " << before << " of " << judged << " within before calibration, " << after << " of "
              << judged << " after\n";
}

}  // namespace

void attach_calibrate(CLI::App& sub, Context& /*ctx*/) {
  static std::string path, reference;
  static app::CalibrationOptions o;
  static bool json = false, show = false, clear = false;
  sub.add_option("DB", path, "The database whose stored measurements are calibrated")->required();
  sub.add_option("--reference", reference,
                 "CSV of people measured by the reference: subject,<measurement>_mm|_cm|_m,... (the subject ids as imported)");
  sub.add_option("--hold-out", o.hold_out, "The share of the people judged after calibration and not calibrated on")
      ->capture_default_str();
  sub.add_option("--seed", o.seed, "Which people are held out")->capture_default_str();
  sub.add_flag("--dry-run", o.dry_run, "Report; store nothing");
  sub.add_flag("--json", json, "The report as JSON, metres");
  sub.add_flag("--show", show, "The calibration in force: its biases and where they came from");
  sub.add_flag("--clear", clear, "Stop calibrating (calibrated_bodies is then bodies); the history stays");
  sub.callback([] {
    if ((show ? 1 : 0) + (clear ? 1 : 0) + (reference.empty() ? 0 : 1) != 1)
      throw_usage("give one of --reference FILE, --show and --clear");
    if (clear && o.dry_run) throw_usage("--clear changes the database; --dry-run changes nothing: choose one");
    if (show) {
      const store::Connection db = store::open_database(path, false);
      const auto c = store::load_calibration(db);
      if (!c) {
        std::cout << (json ? std::string("null") : "no calibration in force in " + path) << "\n";
        return;
      }
      if (json) {
        std::cout << nlohmann::json::parse(c->report).dump(2) << "\n";
        return;
      }
      std::cout << "calibration " << c->id << " of " << c->created_at << ": from " << c->people << " people of " << c->reference_path
                << " (FNV-1a " << c->reference_hash << "), " << c->held_out << " more held out\n";
      TextTable t({"measurement", "bias (mm)", "95 % (mm)", "sd (mm)", "people"});
      auto biases = c->biases;
      const auto& columns = anthropometry::measurement_column_names();  // the set's order
      auto rank = [&](const std::string& column) { return std::find(columns.begin(), columns.end(), column) - columns.begin(); };
      std::sort(biases.begin(), biases.end(), [&](const auto& a, const auto& b) { return rank(a.column) < rank(b.column); });
      for (const auto& b : biases) t.add_row({b.column, mm(b.bias_m), "±" + mm(b.ci95_half_m), mm(b.sd_m), std::to_string(b.people)});
      std::cout << t.render() << "calibrated_bodies gives the stored measurements less these biases\n";
      return;
    }
    store::Connection db = store::open_database(path, clear || !o.dry_run);
    if (clear) {
      const int cleared = store::clear_calibration(db);
      std::cout << "cleared the calibration of " << cleared << " measurements\n";
      return;
    }
    const app::ReferenceTable ref = app::read_reference(reference);
    const app::CalibrationReport r = app::calibrate(db, ref, o);
    if (json) {
      std::cout << nlohmann::json::parse(r.json()).dump(2) << "\n";
      return;
    }
    print_report(r);
    if (r.id)
      std::cout << "stored calibration " << r.id << ": calibrated_bodies now gives each measurement less its bias\n";
    else
      std::cout << "a dry run: nothing stored\n";
  });
}

}  // namespace bodyspace::cli
