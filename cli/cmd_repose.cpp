// bodyspace repose BODY --pose POSE.bvh [--frame N] --out POSED: skinning transfer + LBS.
#include <iostream>

#include "context.h"
#include "mesh/geometry.h"
#include "mesh/mesh_file.h"
#include "transfer/repose.h"

namespace bodyspace::cli {

void attach_repose(CLI::App& app, Context& ctx) {
  static std::string body_file, pose_file, out;
  static int frame = 0;
  app.add_option("BODY", body_file, "A body in template topology (.ply/.obj/.drc)")->required()->check(CLI::ExistingFile);
  app.add_option("--pose", pose_file, "A BVH pose for the template's skeleton (e.g. MakeHuman's poses/benchmark.bvh)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--frame", frame, "Frame of the BVH")->capture_default_str();
  app.add_option("--out,-o", out)->required();
  app.callback([&ctx] {
    body::MakeHuman& model = ctx.model();
    mesh::Mesh m = mesh::read_mesh(body_file);
    const transfer::Pose pose = transfer::read_bvh(pose_file, frame);
    m.triangles = model.body_template().mesh.triangles;
    const transfer::Reposed r = transfer::repose_checked(m.positions, m.triangles, pose, pose_file, model.skeleton(), model.skin_weights(),
                                                         transfer::default_joint_regressor());
    m.positions = r.positions;
    mesh::write_mesh(m, out);
    std::cout << "wrote " << out << " (" << pose.rotations.size() << " bones posed; " << r.inverted << " of " << m.triangles.rows()
              << " triangles turned inside out by the skinning)\n";
  });
}

}  // namespace bodyspace::cli
