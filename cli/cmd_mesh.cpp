// bodyspace mesh info | convert | decimate
#include <filesystem>
#include <iostream>

#include <nlohmann/json.hpp>

#include "common/errors.h"
#include "common/table.h"
#include "context.h"
#include "mesh/decimate.h"
#include "mesh/geometry.h"
#include "mesh/mesh_file.h"
#include "mesh/topology.h"

namespace bodyspace::cli {

void attach_mesh(CLI::App& sub, Context& /*ctx*/) {
  sub.require_subcommand(1);

  CLI::App* info = sub.add_subcommand("info", "Counts, properties, bounding box, area, volume and holes of a PLY/OBJ file");
  static std::string info_path;
  static bool json = false;
  info->add_option("FILE", info_path, "A .ply or .obj file")->required();
  info->add_flag("--json", json, "Print JSON instead of text");
  info->callback([] {
    const mesh::Mesh m = mesh::read_mesh(info_path);
    const auto box = mesh::bounding_box(m.positions);
    const auto loops = mesh::boundary_loops(m.triangles, m.vertex_count());
    const double area = mesh::surface_area(m.positions, m.triangles);
    const double volume = mesh::enclosed_volume(m.positions, m.triangles);
    std::string props;
    for (auto [has, name] : {std::pair{m.has_normals(), "normals"}, {m.has_confidence(), "confidence"},
                             {m.has_colors(), "colours"}, {m.has_uvs(), "uvs"}})
      if (has) props += std::string(props.empty() ? "" : ", ") + name;
    if (json) {
      nlohmann::ordered_json j;
      j["file"] = info_path;
      j["vertices"] = m.vertex_count();
      j["triangles"] = m.triangle_count();
      j["properties"] = props;
      j["bbox_min"] = {box.min(0), box.min(1), box.min(2)};
      j["bbox_max"] = {box.max(0), box.max(1), box.max(2)};
      j["surface_area"] = area;
      j["volume_capped"] = volume;
      j["boundary_loops"] = loops.size();
      std::cout << j.dump(2) << "\n";
      return;
    }
    std::cout << "file             " << info_path << "\n"
              << "vertices         " << m.vertex_count() << "\n"
              << "triangles        " << m.triangle_count() << "\n"
              << "properties       " << (props.empty() ? "none" : props) << "\n"
              << "bounding box     min " << fixed(box.min(0), 4) << " " << fixed(box.min(1), 4) << " " << fixed(box.min(2), 4)
              << "  max " << fixed(box.max(0), 4) << " " << fixed(box.max(1), 4) << " " << fixed(box.max(2), 4) << "\n"
              << "surface area     " << fixed(area, 5) << "\n"
              << "volume (capped)  " << fixed(volume, 6) << "\n"
              << "boundary loops   " << loops.size() << "\n";
  });

  CLI::App* convert = sub.add_subcommand("convert", "Convert between PLY (binary or ASCII) and OBJ, by the output's extension");
  static std::string in, out;
  static bool ascii = false, big_endian = false;
  convert->add_option("IN", in, "Input .ply/.obj")->required();
  convert->add_option("OUT", out, "Output .ply/.obj")->required();
  convert->add_flag("--ascii", ascii, "Write ASCII PLY");
  convert->add_flag("--big-endian", big_endian, "Write big-endian binary PLY");
  convert->callback([] {
    mesh::PlyWriteOptions o;
    o.format = ascii ? mesh::PlyFormat::ascii : big_endian ? mesh::PlyFormat::binary_big_endian : mesh::PlyFormat::binary_little_endian;
    const mesh::Mesh m = mesh::read_mesh(in);
    mesh::write_mesh(m, out, o);
    std::cout << "wrote " << out << " (" << m.vertex_count() << " vertices, " << m.triangle_count() << " triangles)\n";
  });

  CLI::App* dec = sub.add_subcommand("decimate", "Decimate to a target vertex count (quadric error, no flips)");
  static std::string din, dout;
  static int target = 0;
  dec->add_option("IN", din, "Input .ply/.obj")->required();
  dec->add_option("OUT", dout, "Output .ply/.obj")->required();
  dec->add_option("--vertices", target, "Target vertex count")->required();
  dec->callback([] {
    const mesh::Mesh m = mesh::read_mesh(din);
    const mesh::DecimationResult r = mesh::decimate(m.positions, m.triangles, target);
    mesh::Mesh coarse;
    coarse.positions = r.positions;
    coarse.triangles = r.triangles;
    mesh::write_mesh(coarse, dout);
    double worst = 0;
    const mesh::Points back = r.upsample(r.positions);
    for (int i = 0; i < m.vertex_count(); ++i) worst = std::max(worst, (back.row(i) - m.positions.row(i)).norm());
    std::cout << "wrote " << dout << " (" << coarse.vertex_count() << " vertices, " << coarse.triangle_count()
              << " triangles); farthest fine vertex from the coarse surface: " << fixed(worst, 5) << "\n";
  });
}

}  // namespace bodyspace::cli
