// bodyspace export DB (--subject ID --out FILE | --where EXPR --out DIR [--format ply|obj|drc])
#include <iostream>

#include "app/export.h"
#include "common/errors.h"
#include "context.h"
#include "query/database_conditions.h"
#include "store/database.h"
#include "transfer/gltf_export.h"

namespace bodyspace::cli {

void attach_export(CLI::App& sub, Context& ctx) {
  static std::string path, subject, where, out, format = "ply";
  static bool all = false, skip_damaged = false;
  sub.add_option("DB", path, "The database")->required();
  sub.add_option("--subject", subject, "One subject (its id as imported); --out is then a file (.ply, .obj, .drc)");
  sub.add_option("--where", where,
                 "An SQL condition over the bodies view (e.g. \"sex = 'F' AND height_m > 1.7\"); --out is a folder");
  sub.add_flag("--all", all, "Every subject; --out is a folder");
  sub.add_option("--format", format, "File format for a selection")
      ->check(CLI::IsMember({"ply", "obj", "drc"}))
      ->capture_default_str();
  sub.add_flag("--skip-damaged", skip_damaged, "Leave out the fits whose stored bytes are damaged, listing them (else nothing is written)");
  sub.add_option("--out,-o", out,
                 "Output file (one subject: .ply, .obj, .drc, or .glb with skeleton and skin) or folder (a selection)")
      ->required();
  sub.callback([&ctx] {
    const int modes = !subject.empty() + !where.empty() + all;
    if (modes != 1) throw_usage("give exactly one of --subject, --where and --all");
    const store::Connection db = store::open_database(path, false);
    if (!subject.empty() && std::filesystem::path(out).extension() == ".glb") {
      store::CodecCache codecs(db);
      const mesh::Mesh body = app::subject_body(db, codecs, subject);
      transfer::write_glb(transfer::makehuman_gltf_body(ctx.model(), body.positions), out);
      std::cout << "wrote " << out << " (skinned: " << ctx.model().skeleton().bones.size() << " joints)\n";
      return;
    }
    if (!subject.empty()) {
      app::export_subject(db, subject, out);
      std::cout << "wrote " << out << "\n";
      return;
    }
    // The condition runs through the query engine (read-only, one statement).
    const app::ExportSummary s = app::export_fits(db, query::DatabaseConditions(path), where, out, "." + format, skip_damaged);
    for (const auto& d : s.skipped) std::cerr << path << ": skipped damaged " << d.description() << "\n";
    std::cout << "wrote " << s.written << " bodies to " << out << (s.skipped.empty() ? "" : ", skipped " + std::to_string(s.skipped.size()) + " damaged")
              << "\n";
  });
}

}  // namespace bodyspace::cli
