// bodyspace: the command-line program. The library does the work; this file holds the
// table of subcommands and turns errors into messages and exit codes.
#include <cstdio>
#include <iostream>

#include <CLI/CLI.hpp>

#include "common/errors.h"
#include "common/parallel.h"
#include "common/version.h"
#include "context.h"
#include "environment.h"

namespace bodyspace::cli {

body::DataLocation Context::data_location() const {
  if (data) return body::find_makehuman_data(data, "--data");
  if (const auto env = data_folder_from_environment()) return body::find_makehuman_data(env, "$BODYSPACE_MAKEHUMAN_DATA");
  return body::find_makehuman_data();
}

body::MakeHuman& Context::model() {
  if (!model_) model_ = std::make_unique<body::MakeHuman>(data_location());
  return *model_;
}

namespace {
const Command kCommands[] = {
    {"template", "The template body: counts, bounding box, landmarks, where the data was found", attach_template},
    {"makehuman", "Generate a seeded population of MakeHuman bodies with demographics", attach_makehuman},
    {"mesh", "Inspect, convert and decimate PLY/OBJ meshes", attach_mesh},
    {"scan-sim", "Virtual whole-body range scan of a body (or a population): scan.ply, markers.csv, meta.json", attach_scan_sim},
    {"fit", "Fit the template to a scan (Allen et al. 2003): per-vertex affine registration with markers", attach_fit},
    {"measure", "Standard body measurements (ISO 8559-1, ISO 7250-1) of bodies in the template's topology", attach_measure},
    {"sizes", "Sizing tables: percentiles of every measurement by sex and age band, of a database or a synthesized population", attach_sizes},
    {"calibrate", "Calibrate the stored measurements against a reference (tape, reference bodies), judged as ISO 20685-1 judges a scanner", attach_calibrate},
    {"score", "Per-vertex error of a fitted body against its ground truth, split by what the scan saw", attach_score},
    {"render", "Shaded PNG pictures of bodies (front, side, back views)", attach_render},
    {"db", "The shape database: init, info, check, migrate, measure, merge, copy, landmarks, schema", attach_db},
    {"import", "Import a manifest of subjects (fitted bodies, or scans to fit) into a database", attach_import},
    {"populate", "Synthesized people from a model into a database (optionally with the demographics of a CSV)", attach_populate},
    {"slurm", "Fit a manifest on a Slurm cluster: an array job of import shards, then a merge job (written, optionally submitted)", attach_slurm},
    {"export", "Write bodies from a database as PLY, OBJ or Draco files", attach_export},
    {"model", "PCA shape models: build, list, show, drop, synthesize, edit, fit-markers, fit-scan, morph, evaluate", attach_model},
    {"query", "SQL over the shape database, with model statements and body functions (a shell on a terminal)", attach_query},
    {"skeleton", "Skeleton transfer: learn the joint regressor, or give the joints of a body", attach_skeleton},
    {"repose", "Pose a body with the template's skeleton and skin weights (BVH poses)", attach_repose},
    {"convert", "Convert a body file; .glb gets the skeleton, skin weights and texture, ready to animate", attach_convert},
    {"texture-transfer", "A scan's colours onto its fitted body (per vertex, and baked into the template's UV space)", attach_texture_transfer},
};
}  // namespace

int run(int argc, char** argv) {
  CLI::App app{"bodyspace: build and query a statistical space of human body shapes\n"
               "(after Allen, Curless & Popovic, SIGGRAPH 2003)",
               "bodyspace"};
  app.set_version_flag("--version", std::string("bodyspace ") + std::string(version()));
  app.require_subcommand(1);
  Context ctx;
  app.add_option("--data", ctx.data, "MakeHuman data folder (default: $BODYSPACE_MAKEHUMAN_DATA, then ../shared/data/makehuman)")
      ->check(CLI::ExistingDirectory);
  app.add_flag("-q,--quiet", ctx.quiet, "No progress display");
  static int threads = 0;
  app.add_option("--threads", threads, "Threads for work spread over cores (0: one a core); import --jobs sets the fits' own")
      ->check(CLI::Range(0, 1024))
      ->each([](const std::string& v) { set_default_threads(std::stoi(v)); });
  for (const Command& c : kCommands) {
    CLI::App* sub = app.add_subcommand(c.name, c.help);
    sub->fallthrough();
    c.attach(*sub, ctx);
  }
  try {
    apply_environment();
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "bodyspace: error: " << e.what() << "\nRun 'bodyspace --help' for usage.\n";
    return 2;
  } catch (const Error& e) {
    std::cerr << "bodyspace: error: " << describe(e) << "\n";
    return exit_code(e.kind());
  } catch (const std::exception& e) {
    std::cerr << "bodyspace: error: internal: " << e.what() << "\n";
    return 70;
  }
  return 0;
}

}  // namespace bodyspace::cli

int main(int argc, char** argv) {
  // run() reports every error it expects; what escapes it (building the command table, or an
  // error while reporting one) still ends with a message and a status, not std::terminate.
  try {
    return bodyspace::cli::run(argc, argv);
  } catch (...) {
    std::fputs("bodyspace: error: internal: unexpected failure\n", stderr);
    return 70;
  }
}
