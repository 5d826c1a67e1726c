// bodyspace model build|list|show|drop|synthesize|edit|fit-markers|fit-scan|morph|evaluate
#include <filesystem>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>

#include "app/export.h"
#include "app/member_bodies.h"
#include "app/model_actions.h"
#include "app/model_building.h"
#include "app/sound_fits.h"
#include "body/measurements.h"
#include "common/errors.h"
#include "common/file_util.h"
#include "common/table.h"
#include "context.h"
#include "mesh/mesh_file.h"
#include "model/evaluation.h"
#include "model/synthesis.h"
#include "query/selection.h"
#include "render/evaluation_plot.h"
#include "scan/markers.h"
#include "store/database.h"
#include "store/models.h"

namespace bodyspace::cli {
namespace {
std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (!cur.empty()) out.push_back(cur);
  return out;
}

// "height=1.8,weight=80" -> {height: 1.8, weight: 80}
std::map<std::string, double> assignments(const std::string& s, const char* option) {
  std::map<std::string, double> out;
  for (const auto& part : split(s, ',')) {
    const auto eq = part.find('=');
    if (eq == std::string::npos) throw_usage(std::string(option) + ": '" + part + "' is not NAME=VALUE");
    try {
      size_t used = 0;
      const double v = std::stod(part.substr(eq + 1), &used);
      if (used != part.size() - eq - 1) throw std::invalid_argument("");
      out[part.substr(0, eq)] = v;
    } catch (const std::exception&) {
      throw_usage(std::string(option) + ": '" + part.substr(eq + 1) + "' is not a number");
    }
  }
  return out;
}

}  // namespace

void attach_model(CLI::App& app, Context& ctx) {
  app.require_subcommand(1);
  static std::string path, name, where, features = "height,weight", out, subject, delta, markers, scan, from, to, with,
                                        plot, pose_kind = "unposed", landmarks;
  static int components = 0, count = 10, max_k = 30, samples = 1000;
  static double variance = 0.95, truncate = 0, blend = 0.5, sigma_mm = 5;
  static std::uint64_t seed = 1;
  static bool json = false, no_refine = false, replace = false, skip_damaged = false;
  static std::string pca_method = "automatic";
  static int oversampling = 10, power_iterations = 3;

  CLI::App* build = app.add_subcommand("build", "PCA of a selection of bodies, stored in the database");
  build->add_option("DB", path)->required();
  build->add_option("NAME", name)->required();
  build->add_option("--where", where, "SQL condition over the bodies view (default: every body)");
  build->add_option("--components,-k", components,
                    "Components to keep (default: the fewest whose leave-one-out generalisation error is within 1 mm or 5 % of the lowest)");
  CLI::Option* variance_option = build->add_option("--variance", variance, "Keep the fewest components that explain this share instead");
  build->add_option("--pose", pose_kind, "unposed: each body unposed to the template's rest pose first (its components describe "
                                         "identity, not stance); as-fitted: the bodies as fitted")
      ->check(CLI::IsMember({"unposed", "as-fitted"}))
      ->capture_default_str();
  build
      ->add_option("--features", features,
                   "Features for the feature map (height, weight, age, or subject columns; '' for none)")
      ->capture_default_str();
  build->add_flag("--replace", replace, "Replace a model of that name");
  build->add_flag("--skip-damaged", skip_damaged, "Build without the fits whose stored bytes are damaged, listing them (else none is built)");
  build->add_option("--pca", pca_method,
                    "automatic: exact (the Gram matrix) for up to 2000 bodies that fit 1 GB, else randomized and streamed in "
                    "blocks; gram: always exact (all bodies in memory); randomized: always streamed")
      ->check(CLI::IsMember({"automatic", "gram", "exact", "randomized"}))
      ->capture_default_str();
  build->add_option("--oversampling", oversampling, "Randomized PCA: directions carried beyond the components")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  build->add_option("--power-iterations", power_iterations, "Randomized PCA: passes over the bodies beyond the first")
      ->check(CLI::Range(0, 50))
      ->capture_default_str();
  build->add_option("--seed", seed, "Randomized PCA: the seed of its random start (the same seed, the same model)")
      ->capture_default_str();
  build->callback([variance_option, &ctx] {
    const auto t0 = std::chrono::steady_clock::now();
    // The condition runs through the query engine (read-only, one statement); the fits it
    // chose are then read by id.
    const std::vector<std::int64_t> chosen = query::select_fit_ids(path, where);
    store::Connection db = store::open_database(path, true);
    std::vector<store::DamagedFit> skipped;
    const std::vector<std::int64_t> ids = app::sound_fits(db, chosen, skip_damaged, skipped);
    for (const auto& d : skipped) std::cerr << path << ": skipped damaged " << d.description() << "\n";
    app::ModelSpec spec;
    spec.name = name;
    spec.selection = where.empty() ? "all bodies" : where;
    if (components > 0 && variance_option->count() > 0) throw_usage("give --components or --variance, not both");
    if (components > 0) spec.components = components;
    if (variance_option->count() > 0) spec.variance = variance;
    spec.pose = pose_kind == "as-fitted" ? app::ModelSpec::Pose::as_fitted : app::ModelSpec::Pose::unposed;
    spec.features = split(features, ',');
    spec.if_exists = replace ? app::ModelSpec::IfExists::replace : app::ModelSpec::IfExists::fail;
    spec.pca_method = model::parse_pca_method(pca_method);
    spec.oversampling = oversampling;
    spec.power_iterations = power_iterations;
    spec.seed = seed;
    spec.progress = !ctx.quiet;
    store::Selection sel = store::read_selection(db, ids, spec.features);
    app::ModelMembers members;
    members.template_id = sel.template_id;
    members.fit_ids = std::move(sel.fit_ids);
    members.features = std::move(sel.features);
    const app::BuiltModel built = app::build_model(db, spec, std::move(members));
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

  CLI::App* list = app.add_subcommand("list", "The models in a database");
  list->add_option("DB", path)->required();
  list->callback([] {
    const store::Connection db = store::open_database(path, false);
    TextTable table({"model", "components", "members", "MB", "selection", "created"});
    for (const auto& m : store::list_models(db))
      table.add_row({m.name, std::to_string(m.components), std::to_string(m.members),
                     fixed(static_cast<double>(m.bytes) / 1048576, 1), m.selection, m.created_at});
    std::cout << table.render();
  });

  CLI::App* show = app.add_subcommand("show", "A model's components, variances and feature map");
  show->add_option("DB", path)->required();
  show->add_option("NAME", name)->required();
  show->add_flag("--json", json, "Print JSON");
  show->callback([] {
    const store::Connection db = store::open_database(path, false);
    const store::StoredModel m = store::load_model(db, name);
    nlohmann::ordered_json j = {{"name", m.name},
                                {"selection", m.selection},
                                {"members", m.members.size()},
                                {"components", m.model.component_count()},
                                {"pose", app::model_pose_description(m.options_json)},
                                {"pca", app::model_pca_description(m.options_json)},
                                {"options", nlohmann::json::parse(m.options_json)},
                                {"created_at", m.created_at}};
    std::vector<double> sd, cumulative;
    double c = 0;
    // Per component: the RMS displacement of a vertex at one standard deviation, in mm.
    const double n = static_cast<double>(m.model.vertex_count());
    for (Eigen::Index i = 0; i < m.model.variances.size(); ++i) {
      sd.push_back(1000 * std::sqrt(m.model.variances(i) / n));
      c += m.model.variances(i);
      cumulative.push_back(c / m.model.total_variance);
    }
    j["sigma_vertex_rms_mm"] = sd;
    j["compactness"] = cumulative;
    if (m.features) {
      j["features"] = m.features->names;
      j["feature_r2"] = std::vector<double>(m.features->r2.data(), m.features->r2.data() + m.features->r2.size());
      j["weights_r2"] = m.features->weights_r2;
    }
    if (json) {
      std::cout << j.dump(2) << "\n";
      return;
    }
    std::cout << "model " << m.name << ": " << m.model.component_count() << " components of " << m.members.size()
              << " bodies (" << m.selection << "), made " << m.created_at << "\n";
    std::cout << "bodies " << app::model_pose_description(m.options_json) << "\n";
    std::cout << "PCA: " << app::model_pca_description(m.options_json) << "\n";
    TextTable table({"component", "sigma_vertex_rms_mm", "cumulative_variance"});
    for (size_t i = 0; i < sd.size() && i < 10; ++i)
      table.add_row({std::to_string(i + 1), fixed(sd[i], 2), fixed(cumulative[i], 4)});
    std::cout << table.render();
    if (m.features)
      for (size_t i = 0; i < m.features->names.size(); ++i)
        std::cout << "feature " << m.features->names[i] << ": R^2 "
                  << fixed(m.features->r2(static_cast<Eigen::Index>(i)), 3) << "\n";
  });

  CLI::App* drop = app.add_subcommand("drop", "Delete a model");
  drop->add_option("DB", path)->required();
  drop->add_option("NAME", name)->required();
  drop->callback([] {
    store::Connection db = store::open_database(path, true);
    store::drop_model(db, name);
    std::cout << "dropped model '" << name << "'\n";
  });

  CLI::App* synth = app.add_subcommand(
      "synthesize", "New bodies: random draws from the model, or the average person with given features");
  synth->add_option("DB", path)->required();
  synth->add_option("NAME", name)->required();
  synth->add_option("--count,-n", count, "How many random bodies")->capture_default_str();
  synth->add_option("--seed", seed, "Random seed")->capture_default_str();
  synth->add_option("--truncate", truncate, "Redraw weights beyond this many sigma (0: none)");
  synth->add_option("--features", with, "The average person with these features instead, e.g. height=1.8,weight=80");
  synth->add_option("--out,-o", out, "Folder (random bodies: synth_0001.ply ...) or file (--features)")->required();
  synth->callback([] {
    const store::Connection db = store::open_database(path, false);
    const store::StoredModel m = store::load_model(db, name);
    if (!with.empty()) {
      const mesh::Mesh body = app::person_with_features(db, m, assignments(with, "--features"));
      mesh::write_mesh(body, out);
      std::cout << "wrote " << out << ": stature " << fixed(body::measure(body.positions, body.triangles).stature_m, 4)
                << " m\n";
      return;
    }
    model::SynthesisOptions o;
    o.count = count;
    o.seed = seed;
    o.truncate_sigma = truncate;
    const body::BodyMatrix bodies = model::synthesize(m.model, model::sample_weights(m.model, o));
    std::filesystem::create_directories(out);
    const store::TemplateRecord t = store::load_template(db, m.template_id);
    mesh::Mesh mm;
    mm.triangles = t.triangles;
    for (Eigen::Index i = 0; i < bodies.rows(); ++i) {
      mm.positions = body::as_body(bodies.row(i).transpose());
      char file[32];
      std::snprintf(file, sizeof file, "synth_%04ld.ply", static_cast<long>(i + 1));
      mesh::write_mesh(mm, std::filesystem::path(out) / file);
    }
    std::cout << "wrote " << bodies.rows() << " bodies to " << out << "\n";
  });

  CLI::App* edit =
      app.add_subcommand("edit", "Change a subject's features (delta p = M delta f): taller by 5 cm, 10 kg heavier");
  edit->add_option("DB", path)->required();
  edit->add_option("NAME", name)->required();
  edit->add_option("--subject", subject)->required();
  edit->add_option("--delta", delta, "Feature changes, e.g. height=0.05,weight=10 (metres, kilograms, years)")
      ->required();
  edit->add_option("--out,-o", out)->required();
  edit->callback([] {
    const store::Connection db = store::open_database(path, false);
    const store::StoredModel m = store::load_model(db, name);
    const app::EditedBody e = app::edit_subject(db, m, subject, assignments(delta, "--delta"));
    const mesh::Mesh& person = e.before;
    const mesh::Mesh& edited = e.after;
    mesh::write_mesh(edited, out);
    std::cout << "wrote " << out << ": stature "
              << fixed(body::measure(person.positions, person.triangles).stature_m, 4) << " -> "
              << fixed(body::measure(edited.positions, edited.triangles).stature_m, 4) << " m\n";
  });

  CLI::App* fm =
      app.add_subcommand("fit-markers", "Fit the model to markers alone (pose + PCA weights under the prior)");
  fm->add_option("DB", path)->required();
  fm->add_option("NAME", name)->required();
  fm->add_option("--markers", markers, "name,x,y,z CSV in metres")->required()->check(CLI::ExistingFile);
  fm->add_option("--sigma-mm", sigma_mm, "Marker noise")->capture_default_str();
  fm->add_option("--landmarks", landmarks, "A name,vertex CSV, or a set stored with db landmarks add, naming the markers' template vertices (default: the template's landmarks)");
  fm->add_option("--out,-o", out)->required();
  fm->callback([] {
    const store::Connection db = store::open_database(path, false);
    const store::StoredModel m = store::load_model(db, name);
    const auto ms = scan::parse_markers(read_file(markers), markers);
    const app::LandmarkChoice names(db, m, landmarks);
    const app::ModelFit r = app::fit_markers_result(db, m, ms, sigma_mm / 1000, names.names());
    mesh::write_mesh(r.mesh, out);
    std::cout << "wrote " << out << ": " << ms.size() << " markers, residual " << fixed(1000 * r.marker_rms_m, 2) << " mm RMS, pose up to "
              << fixed(r.match.pose_max_deg(), 1) << " degrees, " << fixed(r.match.seconds, 2) << " s\n";
  });
  CLI::App* fs =
      app.add_subcommand("fit-scan", "Fit a scan with no markers: the model's search over yaw, pose and shape, then the non-rigid fit from it");
  fs->add_option("DB", path)->required();
  fs->add_option("NAME", name)->required();
  fs->add_option("--scan", scan)->required()->check(CLI::ExistingFile);
  fs->add_flag("--no-refine", no_refine, "Stop after the model's search");
  fs->add_option("--markers", markers, "The scan's markers: fitted with the scan (the model as the registration's prior)")
      ->check(CLI::ExistingFile);
  CLI::Option* fs_sigma = fs->add_option("--sigma-mm", sigma_mm, "Marker noise (with --markers)")->capture_default_str();
  fs->add_option("--landmarks", landmarks, "A name,vertex CSV or a stored set naming the markers' template vertices (with --markers)");
  fs->add_option("--out,-o", out)->required();
  fs->callback([fs_sigma] {
    if (markers.empty() && !landmarks.empty()) throw_usage("--landmarks names the markers of --markers; give --markers too");
    if (markers.empty() && fs_sigma->count() > 0) throw_usage("--sigma-mm is the noise of --markers; give --markers too");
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
  CLI::App* mo = app.add_subcommand("morph", "Blend two subjects' bodies: (1 - t) A + t B");
  mo->add_option("DB", path)->required();
  mo->add_option("--from", from)->required();
  mo->add_option("--to", to)->required();
  mo->add_option("--t", blend, "0: --from, 1: --to")->capture_default_str();
  mo->add_option("--out,-o", out)->required();
  mo->callback([] {
    const store::Connection db = store::open_database(path, false);
    store::CodecCache codecs(db);
    const mesh::Mesh a = app::subject_body(db, codecs, from), b = app::subject_body(db, codecs, to);
    mesh::Mesh m = a;
    m.positions = model::morph(a.positions, b.positions, blend);
    mesh::write_mesh(m, out);
    std::cout << "wrote " << out << "\n";
  });

  CLI::App* ev = app.add_subcommand("evaluate", "Compactness, generalisation and specificity against k (CSV)");
  ev->add_option("DB", path)->required();
  ev->add_option("NAME", name, "A model: its members are evaluated")->required();
  ev->add_option("--max-components", max_k)->capture_default_str();
  ev->add_option("--samples", samples, "Random samples for specificity")->capture_default_str();
  ev->add_option("--seed", seed)->capture_default_str();
  static int evaluated = 500;
  ev->add_option("--bodies", evaluated, "Evaluate on an even sample of this many members at most (leave-one-out costs grow as m^4)")
      ->check(CLI::Range(3, 100000))
      ->capture_default_str();
  ev->add_option("--out,-o", out, "CSV file")->required();
  ev->add_option("--plot", plot,
                 "Also draw the three curves against k as PNG (compactness, generalisation mm, specificity mm)");
  ev->callback([] {
    store::Connection db = store::open_database(path, true);
    const store::StoredModel m = store::load_model(db, name);
    // The members as the model saw them (unposed when it was built so), an even sample of
    // them past --bodies, read block by block into the Gram matrix.
    std::vector<std::int64_t> chosen = m.members;
    if (chosen.size() > static_cast<size_t>(evaluated)) {
      chosen.clear();
      for (size_t i = 0; i < static_cast<size_t>(evaluated); ++i) chosen.push_back(m.members[i * m.members.size() / static_cast<size_t>(evaluated)]);
      std::cout << "evaluating an even sample of " << chosen.size() << " of the model's " << m.members.size() << " members\n";
    }
    app::MemberBodies members(db, m.template_id, chosen, app::options_unposed(m.options_json));
    members.prepare_poses(db);
    model::EvaluationOptions o;
    o.max_components = max_k;
    o.samples = samples;
    o.seed = seed;
    const model::Evaluation e = model::evaluate_model(members, o);
    write_file_atomic(out, model::evaluation_csv(e));
    if (!plot.empty()) write_png(render::plot_evaluation(e), plot);
    std::cout << "wrote " << out << " (k = 1.." << max_k << "): at k = " << max_k << " compactness "
              << fixed(e.compactness.back(), 3) << ", generalisation " << fixed(e.generalisation_mm.back(), 2)
              << " mm, specificity " << fixed(e.specificity_mm.back(), 2) << " mm\n";
  });
}

}  // namespace bodyspace::cli
