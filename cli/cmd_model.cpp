// bodyspace model build|list|show|drop|synthesize|edit|fit-markers|fit-scan|morph|evaluate
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "app/export.h"
#include "app/model_actions.h"
#include "app/model_building.h"
#include "app/model_reports.h"
#include "body/measurements.h"
#include "common/errors.h"
#include "common/file_util.h"
#include "common/table.h"
#include "common/text.h"
#include "context.h"
#include "mesh/mesh_file.h"
#include "model/evaluation.h"
#include "model/synthesis.h"
#include "query/database_conditions.h"
#include "render/evaluation_plot.h"
#include "scan/markers.h"
#include "store/database.h"
#include "store/models.h"

namespace bodyspace::cli {
namespace {
// The fields of a comma list, empty ones left out ("" is none, as --features '' asks).
std::vector<std::string> list_of(const std::string& s) {
  std::vector<std::string> out;
  for (std::string_view field : split(s, ','))
    if (!field.empty()) out.emplace_back(field);
  return out;
}

// "height=1.8,weight=80" -> {height: 1.8, weight: 80}
std::map<std::string, double> assignments(const std::string& s, const char* option) {
  std::map<std::string, double> out;
  if (s.empty()) throw_usage(std::string(option) + ": give NAME=VALUE pairs, e.g. height=1.8,weight=80");
  for (const auto& part : list_of(s)) {
    const auto eq = part.find('=');
    if (eq == std::string::npos || eq == 0) throw_usage(std::string(option) + ": '" + part + "' is not NAME=VALUE");
    const std::string name = part.substr(0, eq), text = part.substr(eq + 1);
    // Decimal numbers only: strtod would also take hex ("0x10" is 16), "nan" and "inf".
    const bool decimal = !text.empty() && text.find_first_not_of("0123456789+-.eE") == std::string::npos;
    double v = 0;
    try {
      size_t used = 0;
      v = decimal ? std::stod(text, &used) : 0;
      if (!decimal || used != text.size() || !std::isfinite(v)) throw std::invalid_argument("");
    } catch (const std::exception&) {
      throw_usage(std::string(option) + ": '" + text + "' is not a number");
    }
    if (!out.emplace(name, v).second) throw_usage(std::string(option) + ": '" + name + "' is given twice");
  }
  return out;
}

// Each subcommand: its options (kept in statics, which CLI11 binds to) and its callback.
void attach_build(CLI::App& build, Context& ctx) {
  static std::string path, name, where, features = "height,weight", pose_kind = "unposed", pca_method = "automatic";
  static int components = 0, oversampling = 10, power_iterations = 3;
  static double variance = 0.95;
  static std::uint64_t seed = 1;
  static bool replace = false, skip_damaged = false;
  build.add_option("DB", path)->required();
  build.add_option("NAME", name)->required();
  build.add_option("--where", where, "SQL condition over the bodies view (default: every body)");
  build.add_option("--components,-k", components,
                   "Components to keep (default: the fewest whose leave-one-out generalisation error is within 1 mm or 5 % of the lowest)")
      ->check(CLI::Range(1, 100000));
  CLI::Option* variance_option = build.add_option("--variance", variance, "Keep the fewest components that explain this share instead");
  build.add_option("--pose", pose_kind, "unposed: each body unposed to the template's rest pose first (its components describe "
                                        "identity, not stance); as-fitted: the bodies as fitted")
      ->check(CLI::IsMember({"unposed", "as-fitted"}))
      ->capture_default_str();
  build.add_option("--features", features, "Features for the feature map (height, weight, age, or subject columns; '' for none)")
      ->capture_default_str();
  build.add_flag("--replace", replace, "Replace a model of that name");
  build.add_flag("--skip-damaged", skip_damaged, "Build without the fits whose stored bytes are damaged, listing them (else none is built)");
  build.add_option("--pca", pca_method,
                   "automatic: exact (the Gram matrix) for up to 2000 bodies that fit 1 GB, else randomized and streamed in "
                   "blocks; gram: always exact (all bodies in memory); randomized: always streamed")
      ->check(CLI::IsMember({"automatic", "gram", "exact", "randomized"}))
      ->capture_default_str();
  build.add_option("--oversampling", oversampling, "Randomized PCA: directions carried beyond the components")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  build.add_option("--power-iterations", power_iterations, "Randomized PCA: passes over the bodies beyond the first")
      ->check(CLI::Range(0, 50))
      ->capture_default_str();
  build.add_option("--seed", seed, "Randomized PCA: the seed of its random start (the same seed, the same model)")->capture_default_str();
  build.callback([variance_option, &ctx] {
    const auto t0 = std::chrono::steady_clock::now();
    if (components > 0 && variance_option->count() > 0) throw_usage("give --components or --variance, not both");
    app::ModelSpec spec;
    spec.name = name;
    spec.selection = where.empty() ? "all bodies" : where;
    if (components > 0) spec.components = components;
    if (variance_option->count() > 0) spec.variance = variance;
    spec.pose = pose_kind == "as-fitted" ? app::ModelSpec::Pose::as_fitted : app::ModelSpec::Pose::unposed;
    spec.features = list_of(features);
    spec.if_exists = replace ? app::ModelSpec::IfExists::replace : app::ModelSpec::IfExists::fail;
    spec.pca_method = model::parse_pca_method(pca_method);
    spec.oversampling = oversampling;
    spec.power_iterations = power_iterations;
    spec.seed = seed;
    spec.progress = !ctx.quiet;
    // The condition runs through the query engine (read-only, one statement).
    store::Connection db = store::open_database(path, true);
    std::vector<store::DamagedFit> skipped;
    const app::BuiltModel built = app::build_model_where(db, query::DatabaseConditions(path), where, spec, skip_damaged, skipped);
    for (const auto& d : skipped) std::cerr << path << ": skipped damaged " << d.description() << "\n";
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cout << "model '" << name << "': " << built.components << " components of " << built.bodies << " bodies ("
              << fixed(100 * built.variance_explained, 1) << " % of the variance), " << spec.pose_description() << ", in " << fixed(s, 2)
              << " s\n";
    if (built.chosen) std::cout << "  " << built.chosen->description() << "\n";
    std::cout << "  PCA: " << built.method_description << "\n";
    if (built.poses_estimated) std::cout << "  estimated and stored the poses of " << built.poses_estimated << " fits that had none\n";
    for (size_t j = 0; j < built.feature_r2.size(); ++j)
      std::cout << "  feature " << spec.features[j] << ": R^2 " << fixed(built.feature_r2[j], 3) << "\n";
  });
}

void attach_list(CLI::App& list, Context&) {
  static std::string path;
  list.add_option("DB", path)->required();
  list.callback([] {
    const store::Connection db = store::open_database(path, false);
    TextTable table({"model", "components", "members", "MB", "selection", "created"});
    for (const auto& m : store::list_models(db))
      table.add_row({m.name, std::to_string(m.components), std::to_string(m.members),
                     fixed(static_cast<double>(m.bytes) / 1048576, 1), m.selection, m.created_at});
    std::cout << table.render();
  });
}

nlohmann::ordered_json model_json(const store::StoredModel& m, const app::ComponentSpread& spread) {
  nlohmann::ordered_json j = {{"name", m.name},
                              {"selection", m.selection},
                              {"members", m.members.size()},
                              {"components", m.model.component_count()},
                              {"pose", app::model_pose_description(m.options_json)},
                              {"pca", app::model_pca_description(m.options_json)},
                              {"options", nlohmann::json::parse(m.options_json)},
                              {"created_at", m.created_at}};
  j["sigma_vertex_rms_mm"] = spread.sigma_vertex_rms_mm;
  j["compactness"] = spread.cumulative_variance;
  if (m.features) {
    j["features"] = m.features->names;
    j["feature_r2"] = std::vector<double>(m.features->r2.data(), m.features->r2.data() + m.features->r2.size());
    j["weights_r2"] = m.features->weights_r2;
  }
  return j;
}

void print_model(const store::StoredModel& m, const app::ComponentSpread& spread) {
  std::cout << "model " << m.name << ": " << m.model.component_count() << " components of " << m.members.size() << " bodies ("
            << m.selection << "), made " << m.created_at << "\n";
  std::cout << "bodies " << app::model_pose_description(m.options_json) << "\n";
  std::cout << "PCA: " << app::model_pca_description(m.options_json) << "\n";
  TextTable table({"component", "sigma_vertex_rms_mm", "cumulative_variance"});
  for (size_t i = 0; i < spread.sigma_vertex_rms_mm.size() && i < 10; ++i)
    table.add_row({std::to_string(i + 1), fixed(spread.sigma_vertex_rms_mm[i], 2), fixed(spread.cumulative_variance[i], 4)});
  std::cout << table.render();
  if (m.features)
    for (size_t i = 0; i < m.features->names.size(); ++i)
      std::cout << "feature " << m.features->names[i] << ": R^2 " << fixed(m.features->r2(static_cast<Eigen::Index>(i)), 3) << "\n";
}

void attach_show(CLI::App& show, Context&) {
  static std::string path, name;
  static bool json = false;
  show.add_option("DB", path)->required();
  show.add_option("NAME", name)->required();
  show.add_flag("--json", json, "Print JSON");
  show.callback([] {
    const store::Connection db = store::open_database(path, false);
    const store::StoredModel m = store::load_model(db, name);
    const app::ComponentSpread spread = app::component_spread(m);
    if (json)
      std::cout << model_json(m, spread).dump(2) << "\n";
    else
      print_model(m, spread);
  });
}

void attach_drop(CLI::App& drop, Context&) {
  static std::string path, name;
  drop.add_option("DB", path)->required();
  drop.add_option("NAME", name)->required();
  drop.callback([] {
    store::Connection db = store::open_database(path, true);
    store::drop_model(db, name);
    std::cout << "dropped model '" << name << "'\n";
  });
}

void attach_synthesize(CLI::App& synth, Context&) {
  static std::string path, name, with, out;
  static int count = 10;
  static std::uint64_t seed = 1;
  static double truncate = 0;
  synth.add_option("DB", path)->required();
  synth.add_option("NAME", name)->required();
  synth.add_option("--count,-n", count, "How many random bodies")->capture_default_str();
  synth.add_option("--seed", seed, "Random seed")->capture_default_str();
  synth.add_option("--truncate", truncate, "Redraw weights beyond this many sigma (0: none)");
  CLI::Option* with_option =
      synth.add_option("--features", with, "The average person with these features instead, e.g. height=1.8,weight=80");
  synth.add_option("--out,-o", out, "Folder (random bodies: synth_0001.ply ...) or file (--features)")->required();
  synth.callback([with_option] {
    const store::Connection db = store::open_database(path, false);
    const store::StoredModel m = store::load_model(db, name);
    if (with_option->count() > 0) {
      const mesh::Mesh body = app::person_with_features(db, m, assignments(with, "--features"));
      mesh::write_mesh(body, out);
      std::cout << "wrote " << out << ": stature " << fixed(body::measure(body.positions, body.triangles).stature_m, 4) << " m\n";
      return;
    }
    model::SynthesisOptions o;
    o.count = count;
    o.seed = seed;
    o.truncate_sigma = truncate;
    const long written = app::write_random_bodies(db, m, o, out);
    std::cout << "wrote " << written << " bodies to " << out << "\n";
  });
}

void attach_edit(CLI::App& edit, Context&) {
  static std::string path, name, subject, delta, out;
  edit.add_option("DB", path)->required();
  edit.add_option("NAME", name)->required();
  edit.add_option("--subject", subject)->required();
  edit.add_option("--delta", delta, "Feature changes, e.g. height=0.05,weight=10 (metres, kilograms, years)")->required();
  edit.add_option("--out,-o", out)->required();
  edit.callback([] {
    const store::Connection db = store::open_database(path, false);
    const store::StoredModel m = store::load_model(db, name);
    const app::EditedBody e = app::edit_subject(db, m, subject, assignments(delta, "--delta"));
    mesh::write_mesh(e.after, out);
    std::cout << "wrote " << out << ": stature " << fixed(body::measure(e.before.positions, e.before.triangles).stature_m, 4) << " -> "
              << fixed(body::measure(e.after.positions, e.after.triangles).stature_m, 4) << " m\n";
  });
}

void attach_fit_markers(CLI::App& fm, Context&) {
  static std::string path, name, markers, landmarks, out;
  static double sigma_mm = 5;
  fm.add_option("DB", path)->required();
  fm.add_option("NAME", name)->required();
  fm.add_option("--markers", markers, "name,x,y,z CSV in metres")->required()->check(CLI::ExistingFile);
  fm.add_option("--sigma-mm", sigma_mm, "Marker noise")->capture_default_str();
  fm.add_option("--landmarks", landmarks,
                "A name,vertex CSV, or a set stored with db landmarks add, naming the markers' template vertices (default: the "
                "template's landmarks)");
  fm.add_option("--out,-o", out)->required();
  fm.callback([] {
    const store::Connection db = store::open_database(path, false);
    const store::StoredModel m = store::load_model(db, name);
    const auto ms = scan::parse_markers(read_file(markers), markers);
    const app::LandmarkChoice names(db, m, landmarks);
    const app::ModelFit r = app::fit_markers_result(db, m, ms, sigma_mm / 1000, names.names());
    mesh::write_mesh(r.mesh, out);
    std::cout << "wrote " << out << ": " << ms.size() << " markers, residual " << fixed(1000 * r.marker_rms_m, 2) << " mm RMS, pose up to "
              << fixed(r.match.pose_max_deg(), 1) << " degrees, " << fixed(r.match.seconds, 2) << " s\n";
  });
}

void attach_fit_scan(CLI::App& fs, Context&) {
  static std::string path, name, scan, markers, landmarks, out;
  static double sigma_mm = 5;
  static bool no_refine = false;
  fs.add_option("DB", path)->required();
  fs.add_option("NAME", name)->required();
  fs.add_option("--scan", scan)->required()->check(CLI::ExistingFile);
  fs.add_flag("--no-refine", no_refine, "Stop after the model's search");
  fs.add_option("--markers", markers, "The scan's markers: fitted with the scan (the model as the registration's prior)")
      ->check(CLI::ExistingFile);
  CLI::Option* sigma_option = fs.add_option("--sigma-mm", sigma_mm, "Marker noise (with --markers)")->capture_default_str();
  fs.add_option("--landmarks", landmarks, "A name,vertex CSV or a stored set naming the markers' template vertices (with --markers)");
  fs.add_option("--out,-o", out)->required();
  fs.callback([sigma_option] {
    if (markers.empty() && !landmarks.empty()) throw_usage("--landmarks names the markers of --markers; give --markers too");
    if (markers.empty() && sigma_option->count() > 0) throw_usage("--sigma-mm is the noise of --markers; give --markers too");
    const store::Connection db = store::open_database(path, false);
    const store::StoredModel m = store::load_model(db, name);
    app::ModelFit r;
    if (!markers.empty()) {
      if (no_refine)
        throw_usage("--no-refine is for the markerless search; with --markers, model fit-markers gives the fit alone");
      const auto ms = scan::parse_markers(read_file(markers), markers);
      const app::LandmarkChoice names(db, m, landmarks);
      r = app::fit_scan_markers_result(db, m, mesh::read_mesh(scan), ms, sigma_mm / 1000, names.names());
      std::cout << "fitted the model to " << ms.size() << " markers and the scan (" << fixed(1000 * r.marker_rms_m, 2)
                << " mm RMS at the markers), refined on the scan\n";
    } else {
      r = app::fit_scan_result(db, m, mesh::read_mesh(scan), !no_refine);
      std::cout << "found the person facing " << fixed(r.match.yaw_deg, 0) << " degrees about the vertical, pose up to "
                << fixed(r.match.pose_max_deg(), 1) << " degrees, " << fixed(1000 * r.match.scan_distance_m, 2) << " mm from the scan"
                << (no_refine ? "" : "; refined") << "\n";
    }
    mesh::write_mesh(r.mesh, out);
    std::cout << "wrote " << out << "\n";
  });
}

void attach_morph(CLI::App& mo, Context&) {
  static std::string path, from, to, out;
  static double blend = 0.5;
  mo.add_option("DB", path)->required();
  mo.add_option("--from", from)->required();
  mo.add_option("--to", to)->required();
  mo.add_option("--t", blend, "0: --from, 1: --to")->capture_default_str();
  mo.add_option("--out,-o", out)->required();
  mo.callback([] {
    const store::Connection db = store::open_database(path, false);
    store::CodecCache codecs(db);
    const mesh::Mesh a = app::subject_body(db, codecs, from), b = app::subject_body(db, codecs, to);
    mesh::Mesh m = a;
    m.positions = model::morph(a.positions, b.positions, blend);
    mesh::write_mesh(m, out);
    std::cout << "wrote " << out << "\n";
  });
}

void attach_evaluate(CLI::App& ev, Context&) {
  static std::string path, name, out, plot;
  static int max_k = 30, samples = 1000, evaluated = 500;
  static std::uint64_t seed = 1;
  ev.add_option("DB", path)->required();
  ev.add_option("NAME", name, "A model: its members are evaluated")->required();
  ev.add_option("--max-components", max_k, "Evaluate k = 1 .. this (the model needs more members than that)")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  ev.add_option("--samples", samples, "Random samples for specificity")->check(CLI::Range(1, 10000000))->capture_default_str();
  ev.add_option("--seed", seed)->capture_default_str();
  ev.add_option("--bodies", evaluated, "Evaluate on an even sample of this many members at most (leave-one-out costs grow as m^4)")
      ->check(CLI::Range(3, 100000))
      ->capture_default_str();
  ev.add_option("--out,-o", out, "CSV file")->required();
  ev.add_option("--plot", plot, "Also draw the three curves against k as PNG (compactness, generalisation mm, specificity mm)");
  ev.callback([] {
    store::Connection db = store::open_database(path, true);
    const store::StoredModel m = store::load_model(db, name);
    model::EvaluationOptions o;
    o.max_components = max_k;
    o.samples = samples;
    o.seed = seed;
    if (m.members.size() > static_cast<size_t>(evaluated))
      std::cout << "evaluating an even sample of " << evaluated << " of the model's " << m.members.size() << " members\n";
    // Too few members for the components asked: said here, where the option's name is known
    // (fewer than 3 is the evaluation's own error).
    const std::size_t sampled = std::min(m.members.size(), static_cast<std::size_t>(evaluated));
    if (sampled >= 3 && static_cast<std::size_t>(max_k) + 1 >= sampled)
      throw_usage("--max-components " + std::to_string(max_k) + ": evaluation up to " + std::to_string(max_k) +
                  " components needs more than " + std::to_string(max_k + 1) + " bodies; there are " + std::to_string(sampled) +
                  ", so at most " + std::to_string(sampled - 2) + " components");
    const model::Evaluation e = app::evaluate_members(db, m, static_cast<std::size_t>(evaluated), o).evaluation;
    write_file_atomic(out, model::evaluation_csv(e));
    if (!plot.empty()) write_png(render::plot_evaluation(e), plot);
    std::cout << "wrote " << out << " (k = 1.." << max_k << "): at k = " << max_k << " compactness " << fixed(e.compactness.back(), 3)
              << ", generalisation " << fixed(e.generalisation_mm.back(), 2) << " mm, specificity " << fixed(e.specificity_mm.back(), 2)
              << " mm\n";
  });
}

// The subcommands of `bodyspace model`, a row each (as ninja lists its tools).
const Command kModelCommands[] = {
    {"build", "PCA of a selection of bodies, stored in the database", attach_build},
    {"list", "The models in a database", attach_list},
    {"show", "A model's components, variances and feature map", attach_show},
    {"drop", "Delete a model", attach_drop},
    {"synthesize", "New bodies: random draws from the model, or the average person with given features", attach_synthesize},
    {"edit", "Change a subject's features (delta p = M delta f): taller by 5 cm, 10 kg heavier", attach_edit},
    {"fit-markers", "Fit the model to markers alone (pose + PCA weights under the prior)", attach_fit_markers},
    {"fit-scan", "Fit a scan with no markers: the model's search over yaw, pose and shape, then the non-rigid fit from it",
     attach_fit_scan},
    {"morph", "Blend two subjects' bodies: (1 - t) A + t B", attach_morph},
    {"evaluate", "Compactness, generalisation and specificity against k (CSV)", attach_evaluate},
};

}  // namespace

void attach_model(CLI::App& app, Context& ctx) {
  attach_table(app, kModelCommands, ctx);
}

}  // namespace bodyspace::cli
