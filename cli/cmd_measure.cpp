// bodyspace measure BODY... [--only NAME,...] [--standard-posture] [--csv|--json] [--pictures DIR] [--sheet PNG] [--list]
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>

#include <nlohmann/json.hpp>

#include "anthropometry/measurer.h"
#include "app/measure_files.h"
#include "app/template_record.h"
#include "common/errors.h"
#include "common/table.h"
#include "context.h"
#include "render/measurement_picture.h"

namespace bodyspace::cli {

namespace {

void print_json(const app::MeasuredFiles& m) {
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t b = 0; b < m.files.size(); ++b) {
    nlohmann::json values = nlohmann::json::object();
    for (std::size_t i = 0; i < m.names.size(); ++i)
      values[m.names[i]] = std::isfinite(m.values[b][i]) ? nlohmann::json(m.values[b][i]) : nlohmann::json(nullptr);
    nlohmann::json body_out = {{"body", m.files[b]}, {"unit", "m"}, {"posture", m.postures[b]}, {"measurements", values}};
    nlohmann::json why = nlohmann::json::object();
    for (std::size_t i = 0; i < m.names.size(); ++i)
      if (!m.why_not[b][i].empty()) why[m.names[i]] = m.why_not[b][i];
    if (!why.empty()) body_out["not_taken"] = why;
    out.push_back(body_out);
  }
  std::cout << out.dump(2) << "\n";
}

// Each body's posture (with --standard-posture) and the reason for each measurement not taken.
void print_notes(const app::MeasuredFiles& m, bool standard_posture, std::ostream& out) {
  for (std::size_t b = 0; b < m.files.size(); ++b) {
    if (standard_posture) out << m.files[b] << ": posture: " << m.postures[b] << "\n";
    for (std::size_t i = 0; i < m.names.size(); ++i)
      if (!m.why_not[b][i].empty()) out << m.files[b] << ": " << m.names[i] << " not taken: " << m.why_not[b][i] << "\n";
  }
}

void print_csv(const app::MeasuredFiles& m, bool standard_posture) {
  std::cout << "body";
  for (const auto& n : m.names) std::cout << "," << n << "_m";
  std::cout << "\n";
  for (std::size_t b = 0; b < m.files.size(); ++b) {
    std::cout << m.files[b];  // a path with a comma would need quoting
    for (double v : m.values[b]) std::cout << "," << (std::isfinite(v) ? fixed(v, 4) : "");
    std::cout << "\n";
  }
  print_notes(m, standard_posture, std::cerr);  // beside the table rather than in it
}

void print_table(const app::MeasuredFiles& m, bool standard_posture) {
  std::vector<std::string> header = {"measurement (cm)"};
  // Each body by its file name, or by its path where two share a name (a fit and its truth).
  for (const auto& f : m.files) {
    const auto name = std::filesystem::path(f).filename();
    const auto same = std::count_if(m.files.begin(), m.files.end(), [&](const std::string& g) { return std::filesystem::path(g).filename() == name; });
    header.push_back(same > 1 ? f : name.string());
  }
  TextTable table(header);
  for (std::size_t i = 0; i < m.names.size(); ++i) {
    std::vector<std::string> row = {m.names[i]};
    for (const auto& v : m.values) row.push_back(std::isfinite(v[i]) ? fixed(100 * v[i], 1) : "-");
    table.add_row(row);
  }
  std::cout << table.render();
  print_notes(m, standard_posture, std::cout);
}

}  // namespace

void attach_measure(CLI::App& sub, Context& ctx) {
  static std::vector<std::string> files, only;
  static bool csv = false, json = false, list = false, standard_posture = false;
  static std::string pictures, sheet;
  sub.add_option("BODY", files, "Bodies in the template's topology (.ply/.obj/.drc: fits, synthesized bodies)");
  sub.add_option("--only", only, "Take only these measurements (names or aliases)")->delimiter(',');
  sub.add_flag("--csv", csv, "One CSV row a body, metres");
  sub.add_flag("--json", json, "JSON: one object a body, metres");
  sub.add_flag("--list", list, "List the measurement set: names, kinds, standards, definitions");
  sub.add_flag("--standard-posture", standard_posture,
               "Measure each body unposed to the template's stance (its pose estimated): for posed bodies (docs/measurements.md)");
  sub.add_option("--pictures", pictures, "Also draw each measurement's path on the first body: DIR/<name>.png");
  sub.add_option("--sheet", sheet, "Also draw every measurement of the set on the first body, numbered, in one PNG");
  sub.callback([&ctx] {
    if (csv && json) throw_usage("--csv and --json: choose one");
    const auto& t = ctx.model().body_template();
    const anthropometry::Measurer measurer = anthropometry::makehuman_measurer(t.mesh.triangles, t.landmarks);
    if (list) {
      TextTable table({"name", "kind", "standard", "how it is taken"});
      for (const auto& d : measurer.definitions())
        table.add_row({d.name, std::string(anthropometry::to_string(d.kind)), d.standard, d.description});
      std::cout << table.render();
      if (files.empty()) return;
    }
    if (files.empty()) throw_usage("no bodies to measure (give BODY files, or --list for the set)");
    std::optional<store::TemplateRecord> record;
    app::StandardPosture posture;
    if (standard_posture) {
      record = app::makehuman_template_record(ctx.model());
      posture = {&record->require_rig(), &record->rest_positions, &record->triangles};
    }
    const app::MeasuredFiles m = app::measure_files(files, measurer, only, posture);
    // The pictures' body (the first), read once for both.
    const mesh::Points body = pictures.empty() && sheet.empty() ? mesh::Points() : app::read_template_body(files.front(), measurer);
    if (!pictures.empty()) {
      std::filesystem::create_directories(pictures);
      for (const auto& name : m.names) {
        const auto path = std::filesystem::path(pictures) / (name + ".png");
        write_png(render::measurement_picture(body, t.mesh.triangles, anthropometry::find_definition(measurer.definitions(), name),
                                              measurer.trace(body, name)),
                  path.string());
      }
      if (!json && !csv) std::cout << "wrote " << m.names.size() << " pictures to " << pictures << "\n";
    }
    if (!sheet.empty()) {
      std::vector<anthropometry::Traced> traced;
      for (const auto& d : measurer.definitions()) traced.push_back(measurer.trace(body, d.name));
      write_png(render::measurement_sheet(body, t.mesh.triangles, measurer.definitions(), traced), sheet);
      if (!json && !csv) std::cout << "wrote " << sheet << "\n";
    }
    if (json)
      print_json(m);
    else if (csv)
      print_csv(m, standard_posture);
    else
      print_table(m, standard_posture);
  });
}

}  // namespace bodyspace::cli
