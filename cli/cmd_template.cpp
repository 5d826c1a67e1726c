// bodyspace template info | landmarks
#include <chrono>
#include <filesystem>
#include <iostream>

#include <nlohmann/json.hpp>

#include "body/landmarks.h"
#include "common/embedded.h"
#include "common/table.h"
#include "context.h"
#include "common/file_util.h"
#include "mesh/geometry.h"
#include "mesh/mesh_file.h"
#include "mesh/obj_io.h"
#include "mesh/topology.h"

namespace bodyspace::cli {
namespace {

// `template info --json`: the counts, the bounding box and where the data was found, as JSON.
void print_template_info_json(body::MakeHuman& model, double load_s) {
  const body::Template& t = model.body_template();
  const auto box = mesh::bounding_box(t.mesh.positions);
  const auto loops = mesh::boundary_loops(t.mesh.triangles, t.vertex_count());
  nlohmann::ordered_json j;
  j["data"] = model.location().path.string();
  j["found_by"] = model.location().found_by;
  j["vertices"] = t.vertex_count();
  j["triangles"] = t.mesh.triangle_count();
  j["base_vertices"] = model.base_vertex_count();
  j["uv_seam_vertices"] = t.seam_vertices.size();
  j["boundary_loops"] = loops.size();
  j["bbox_min"] = {box.min(0), box.min(1), box.min(2)};
  j["bbox_max"] = {box.max(0), box.max(1), box.max(2)};
  j["landmarks"] = t.landmarks.size();
  j["bones"] = model.skeleton().bones.size();
  j["modifiers"] = model.modifiers().size();
  j["load_seconds"] = load_s;
  std::cout << j.dump(2) << "\n";
}

// `template info`: the same as text.
void print_template_info_text(body::MakeHuman& model, double load_s) {
  const body::Template& t = model.body_template();
  const auto box = mesh::bounding_box(t.mesh.positions);
  const auto loops = mesh::boundary_loops(t.mesh.triangles, t.vertex_count());
  std::cout << "template          MakeHuman hm08 'body' group\n"
            << "data              " << model.location().path.string() << "  (found by " << model.location().found_by << ")\n"
            << "vertices          " << t.vertex_count() << "  (base mesh with helpers: " << model.base_vertex_count() << ")\n"
            << "triangles         " << t.mesh.triangle_count() << "\n"
            << "uv seam vertices  " << t.seam_vertices.size() << "\n"
            << "boundary loops    " << loops.size() << "\n"
            << "bounding box (m)  min " << fixed(box.min(0), 3) << " " << fixed(box.min(1), 3) << " " << fixed(box.min(2), 3)
            << "  max " << fixed(box.max(0), 3) << " " << fixed(box.max(1), 3) << " " << fixed(box.max(2), 3) << "\n"
            << "size (m)          " << fixed(box.extent()(0), 3) << " wide, " << fixed(box.extent()(1), 3) << " tall, "
            << fixed(box.extent()(2), 3) << " deep\n"
            << "landmarks         " << t.landmarks.size() << "\n"
            << "skeleton          " << model.skeleton().bones.size() << " bones\n"
            << "modifiers         " << model.modifiers().size() << "\n"
            << "load time         " << fixed(load_s, 3) << " s\n";
}

void attach_template_info(CLI::App& sub, Context& ctx) {
  CLI::App* info = sub.add_subcommand("info", "Counts, bounding box, landmarks and where the MakeHuman data was found");
  static bool json = false;
  info->add_flag("--json", json, "Print JSON instead of text");
  info->callback([&ctx] {
    // The load time is part of what info reports: the data is read on first use, here.
    const auto t0 = std::chrono::steady_clock::now();
    body::MakeHuman& model = ctx.model();
    const double load_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (json) print_template_info_json(model, load_s);
    else print_template_info_text(model, load_s);
  });
}

void attach_template_export(CLI::App& sub, Context& ctx) {
  CLI::App* ex = sub.add_subcommand("export", "Write the neutral template: .obj with seam-exact UVs, or .ply with one UV per vertex");
  static std::string export_path;
  ex->add_option("OUT", export_path, "Output .obj or .ply")->required();
  ex->callback([&ctx] {
    const body::Template& t = ctx.model().body_template();
    if (std::filesystem::path(export_path).extension() == ".obj")
      write_file_atomic(export_path, mesh::serialize_obj(t.mesh, t.texcoords, t.corner_texcoords));
    else
      mesh::write_mesh(t.mesh, export_path);
    std::cout << "wrote " << export_path << " (" << t.vertex_count() << " vertices, " << t.mesh.triangle_count() << " triangles)\n";
  });
}

// `template landmarks --positions`: where each landmark of `set` is on the neutral template.
void print_landmark_positions(const body::Template& t, const std::vector<body::Landmark>& set) {
  const auto normals = mesh::vertex_normals(t.mesh.positions, t.mesh.triangles);
  const auto box = mesh::bounding_box(t.mesh.positions);
  TextTable table({"name", "vertex", "x", "y", "z", "height", "nx", "ny", "nz"});
  for (const auto& l : set) {
    const auto p = t.mesh.positions.row(l.vertex);
    const auto n = normals.row(l.vertex);
    table.add_row({l.name, std::to_string(l.vertex), fixed(p(0), 3), fixed(p(1), 3), fixed(p(2), 3),
                   fixed((p(1) - box.min(1)) / box.extent()(1), 3), fixed(n(0), 2), fixed(n(1), 2), fixed(n(2), 2)});
  }
  std::cout << table.render();
}

void attach_template_landmarks(CLI::App& sub, Context& ctx) {
  CLI::App* lm = sub.add_subcommand("landmarks", "Print the landmark set (name,vertex,description) as CSV");
  static bool derive = false;
  lm->add_flag("--derive", derive,
               "Derive the set anew from data/landmark_rules.csv on the neutral template (this is how data/landmarks.csv is made)");
  static bool positions = false;
  lm->add_flag("--positions", positions,
               "Print where each landmark is on the neutral template instead: x,y,z (m), height as a fraction of "
               "stature, and the surface normal");
  lm->callback([&ctx] {
    body::MakeHuman& model = ctx.model();
    const body::Template& t = model.body_template();
    std::vector<body::Landmark> set = t.landmarks;
    if (derive) {
      const auto rules = body::parse_landmark_rules(embedded::landmark_rules_csv(), "data/landmark_rules.csv");
      set = body::derive_landmarks(rules, t.mesh.positions, t.rest_bone_heads, t.rest_bone_tails);
    }
    if (!positions) {
      if (derive) std::cout << "# generated by 'bodyspace template landmarks --derive' from data/landmark_rules.csv; do not edit\n";
      std::cout << body::landmarks_to_csv(set);
      return;
    }
    print_landmark_positions(t, set);
  });
}

}  // namespace

void attach_template(CLI::App& sub, Context& ctx) {
  sub.require_subcommand(1);
  attach_template_info(sub, ctx);
  attach_template_export(sub, ctx);
  attach_template_landmarks(sub, ctx);
}

}  // namespace bodyspace::cli
