// bodyspace render [BODY...] [--db DB --subject ID... | --db DB --model NAME] --out PICTURE.png
//   [--views front,side,back] [--height H] [--colors] [--errors-against TRUTH --max-mm 20]
#include <chrono>
#include <iostream>

#include "common/errors.h"
#include "context.h"
#include "mesh/mesh_file.h"
#include "render/heat_map.h"
#include "render/shaded_view.h"
#include "store/database.h"
#include "app/export.h"
#include "store/models.h"

namespace bodyspace::cli {

void attach_render(CLI::App& sub, Context& /*ctx*/) {
  static std::vector<std::string> files, subjects;
  static std::string out, db_path, model_name, truth;
  static std::vector<std::string> views = {"front", "side"};
  static int height = 600, components = 5, columns = 0;
  static double max_mm = 20, sigma = 3;
  static bool use_colors = false;
  sub.add_flag("--colors", use_colors, "Use the files' vertex colours (PLY red green blue)");
  sub.add_option("BODY", files, "Bodies (.ply/.obj/.drc) sharing one topology");
  sub.add_option("--db", db_path, "A database to take bodies (--subject) or a model (--model) from");
  sub.add_option("--subject", subjects, "A subject's latest fit (with --db; repeatable)");
  sub.add_option("--model", model_name, "The model-mode sheet of this model (with --db): mean and +/- --sigma along each component");
  sub.add_option("--components", components, "Components in the model sheet")->capture_default_str();
  sub.add_option("--sigma", sigma, "Standard deviations either side in the model sheet")->capture_default_str();
  sub.add_option("--errors-against", truth, "Colour the (one) body by its per-vertex distance from this truth, with a colour bar");
  sub.add_option("--max-mm", max_mm, "Top of the heat map's colour bar")->capture_default_str();
  sub.add_option("--out,-o", out, "PNG to write")->required();
  sub.add_option("--views", views, "Views per body: front, side, back")->delimiter(',')->check(CLI::IsMember({"front", "side", "back"}));
  sub.add_option("--height", height, "Picture height in pixels (a row's, in a grid)")->capture_default_str();
  sub.add_option("--columns", columns, "Bodies a row: a grid of them (0: all in one row)")->capture_default_str();
  sub.callback([] {
    const auto t0 = std::chrono::steady_clock::now();
    render::ViewOptions o;
    o.height = height;
    o.views.clear();
    for (const auto& v : views) o.views.push_back(v == "front" ? render::View::front : v == "side" ? render::View::side : render::View::back);
    std::vector<mesh::Points> bodies;
    std::vector<mesh::Colors> colors;
    mesh::Triangles triangles;
    std::string first;
    auto add = [&](mesh::Mesh m, const std::string& what) {
      if (triangles.size() == 0) triangles = m.triangles, first = what;
      else if (m.triangles != triangles) throw_usage(what + ": its triangles differ from " + first + "'s");
      bodies.push_back(std::move(m.positions));
      colors.push_back(use_colors ? std::move(m.colors) : mesh::Colors());
    };
    for (const auto& f : files) add(mesh::read_mesh(f), f);
    Image img(1, 1);
    if (!db_path.empty()) {
      const store::Connection db = store::open_database(db_path, false);
      if (!model_name.empty()) {
        if (!files.empty() || !subjects.empty()) throw_usage("--model draws a model sheet alone; give no bodies with it");
        const store::StoredModel m = store::load_model(db, model_name);
        img = render::model_sheet(m.model, store::load_template(db, m.template_id).triangles, components, sigma, height / 2);
      }
      store::CodecCache codecs(db);
      for (const auto& s : subjects) add(app::subject_body(db, codecs, s), "subject " + s);
    } else if (!subjects.empty() || !model_name.empty()) {
      throw_usage("--subject and --model need --db");
    }
    if (model_name.empty()) {
      if (bodies.empty()) throw_usage("no bodies: give files, or --db with --subject");
      if (!truth.empty()) {
        if (bodies.size() != 1) throw_usage("--errors-against colours one body; " + std::to_string(bodies.size()) + " given");
        const mesh::Mesh t = mesh::read_mesh(truth);
        if (t.vertex_count() != static_cast<int>(bodies[0].rows()))
          throw_usage(truth + ": " + std::to_string(t.vertex_count()) + " vertices; the body has " + std::to_string(bodies[0].rows()));
        img = render::error_heat_map(bodies[0], t.positions, triangles, max_mm, o);
      } else {
        img = render::render_grid(bodies, triangles, columns, o, colors);
      }
    }
    write_png(img, out);
    std::cout << "wrote " << out << " (" << img.width() << "x" << img.height() << ") in "
              << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s\n";
  });
}

}  // namespace bodyspace::cli
