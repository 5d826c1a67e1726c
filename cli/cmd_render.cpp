// bodyspace render BODY.ply... --out PICTURE.png [--views front,side,back] [--height H]
#include <iostream>

#include "common/errors.h"
#include "context.h"
#include "mesh/mesh_file.h"
#include "render/shaded_view.h"

namespace bodyspace::cli {

void attach_render(CLI::App& sub, Context& /*ctx*/) {
  static std::vector<std::string> files;
  static std::string out;
  static std::vector<std::string> views = {"front", "side"};
  static int height = 600;
  static bool use_colors = false;
  sub.add_flag("--colors", use_colors, "Use the files' vertex colours (PLY red green blue)");
  sub.add_option("BODY", files, "Bodies (.ply/.obj) sharing one topology")->required();
  sub.add_option("--out,-o", out, "PNG to write")->required();
  sub.add_option("--views", views, "Views per body: front, side, back")->delimiter(',')->check(CLI::IsMember({"front", "side", "back"}));
  sub.add_option("--height", height, "Picture height in pixels")->capture_default_str();
  sub.callback([] {
    std::vector<mesh::Points> bodies;
    std::vector<mesh::Colors> colors;
    mesh::Triangles triangles;
    for (const auto& f : files) {
      mesh::Mesh m = mesh::read_mesh(f);
      if (triangles.size() == 0) triangles = m.triangles;
      else if (m.triangles != triangles) throw_usage(f + ": its triangles differ from " + files.front() + "'s");
      bodies.push_back(std::move(m.positions));
      colors.push_back(use_colors ? std::move(m.colors) : mesh::Colors());
    }
    render::ViewOptions o;
    o.height = height;
    o.views.clear();
    for (const auto& v : views) o.views.push_back(v == "front" ? render::View::front : v == "side" ? render::View::side : render::View::back);
    const Image img = render::render_bodies(bodies, triangles, o, colors);
    write_png(img, out);
    std::cout << "wrote " << out << " (" << img.width() << "x" << img.height() << ")\n";
  });
}

}  // namespace bodyspace::cli
