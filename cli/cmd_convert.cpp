// bodyspace convert BODY OUT: a body file to another format; .glb gets the skeleton, the
// skin weights, UVs and (with --texture) the texture, ready to animate.
#include <iostream>

#include "common/errors.h"
#include "common/file_util.h"
#include "common/image.h"
#include "context.h"
#include "mesh/mesh_file.h"
#include "transfer/gltf_export.h"

namespace bodyspace::cli {

void attach_convert(CLI::App& app, Context& ctx) {
  static std::string in, out, texture;
  app.add_option("BODY", in, "A body in template topology (.ply/.obj/.drc)")->required()->check(CLI::ExistingFile);
  app.add_option("OUT", out, "Output: .glb (skinned glTF), .ply, .obj or .drc")->required();
  app.add_option("--texture", texture, "A PNG in the template's UV space, for the .glb's base colour")->check(CLI::ExistingFile);
  app.callback([&ctx] {
    const mesh::Mesh m = mesh::read_mesh(in);
    if (std::filesystem::path(out).extension() != ".glb") {
      if (!texture.empty()) throw_usage("--texture goes with a .glb output");
      mesh::write_mesh(m, out);
      std::cout << "wrote " << out << "\n";
      return;
    }
    std::string png;
    if (!texture.empty()) {
      const Image img = read_png(texture);  // checks that it is a PNG
      if (img.width() < 16 || img.height() < 16 || img.width() > 8192 || img.height() > 8192)
        throw_input(texture + ": a texture is 16 to 8192 pixels a side, not " + std::to_string(img.width()) + "x" + std::to_string(img.height()));
      png = read_file(texture);
    }
    transfer::write_glb(transfer::makehuman_gltf_body(ctx.model(), m.positions, png), out);
    std::cout << "wrote " << out << " (skinned: " << ctx.model().skeleton().bones.size() << " joints" << (png.empty() ? "" : ", textured") << ")\n";
  });
}

}  // namespace bodyspace::cli
