#include <catch2/catch.hpp>

#include <cstdlib>

#include "body/data_dir.h"
#include "body/population.h"
#include "common/file_util.h"
#include "common/image.h"
#include "helpers.h"
#include "mesh/geometry.h"
#include "mesh/mesh_file.h"
#include "render/heat_map.h"
#include "transfer/gltf_export.h"
#include "transfer/makehuman_joints.h"
#include "transfer/nnls.h"
#include "transfer/repose.h"
#include "transfer/texture_transfer.h"

using namespace bodyspace;
using Catch::Matchers::Contains;

namespace {
std::filesystem::path poses() { return body::find_makehuman_data().path / "poses"; }
}  // namespace

TEST_CASE("nnls: the non-negative least-squares solution, sparse where plain least squares goes negative", "[transfer]") {
  Eigen::MatrixXd A(4, 3);
  A << 1, 0, 1, 0, 1, 1, 1, 1, 0, 0.5, 0, 1;
  const Eigen::VectorXd x_true = (Eigen::VectorXd(3) << 0.3, 0, 0.7).finished();
  CHECK((transfer::nnls(A, A * x_true) - x_true).norm() < 1e-9);
  // b pulls x1 negative: NNLS keeps it at 0 and stays optimal (KKT: the gradient there >= 0).
  const Eigen::VectorXd b = (Eigen::VectorXd(4) << 1, -1, 0.2, 0.5).finished();
  const Eigen::VectorXd x = transfer::nnls(A, b);
  CHECK(x.minCoeff() >= 0);
  const Eigen::VectorXd g = A.transpose() * (A * x - b);
  for (Eigen::Index i = 0; i < 3; ++i) CHECK((x(i) > 0 ? std::abs(g(i)) < 1e-9 : g(i) > -1e-9));
}

TEST_CASE("skeleton transfer: the compiled-in regressor puts the joints of held-out bodies within millimetres", "[transfer][data]") {
  auto& model = test::makehuman();
  const auto& r = transfer::default_joint_regressor();
  REQUIRE(r.joints.size() == model.skeleton().joints.size());
  for (std::size_t j = 0; j < r.joints.size(); ++j) {
    double sum = 0;
    for (int k = r.offsets[j]; k < r.offsets[j + 1]; ++k) {
      CHECK(r.weight[static_cast<std::size_t>(k)] >= 0);
      sum += r.weight[static_cast<std::size_t>(k)];
    }
    CHECK(sum == Approx(1).margin(0.02));  // a moved body moves its joints with it
  }
  // People the regressor never saw (its training seed is 1).
  const auto held = transfer::makehuman_joint_set(model, 8, 4242);
  const auto e = transfer::joint_errors(r, held);
  INFO("held-out joints: mean " << e.mean_mm << " mm, p95 " << e.p95_mm << " mm, max " << e.max_mm << " mm (" << e.worst_joint << ")");
  CHECK(e.mean_mm < 3);
  CHECK(e.p95_mm < 12);
  CHECK(e.max_mm < 50);
}

TEST_CASE("reposing: the rest pose gives the body back, a T-pose lifts the arms, few faces turn inside out", "[transfer][data]") {
  auto& model = test::makehuman();
  body::PopulationOptions o;
  o.count = 1;
  o.seed = 3;
  body::Person p = body::draw_person(o, 0);
  const mesh::Points body = body::realise_person(model, p);
  const auto& tris = model.body_template().mesh.triangles;
  const auto& r = transfer::default_joint_regressor();
  const transfer::Reposed same = transfer::repose_checked(body, tris, transfer::Pose{}, "rest", model.skeleton(), model.skin_weights(), r);
  CHECK((same.positions - body).cwiseAbs().maxCoeff() < 1e-12);
  CHECK(same.inverted == 0);
  CHECK(mesh::flipped_triangles(body, same.positions, tris) == 0);

  const transfer::Pose t = transfer::read_bvh(poses() / "tpose.bvh");
  const transfer::Reposed tp = transfer::repose_checked(body, tris, t, "tpose.bvh", model.skeleton(), model.skin_weights(), r);
  const int hand = model.body_template().landmark_index("dactylion_l"), shoulder = model.body_template().landmark_index("acromion_l");
  REQUIRE(hand >= 0);
  REQUIRE(shoulder >= 0);
  const int hv = model.body_template().landmarks[static_cast<std::size_t>(hand)].vertex;
  const int sv = model.body_template().landmarks[static_cast<std::size_t>(shoulder)].vertex;
  CHECK(body(hv, 1) < body(sv, 1) - 0.3);                           // at rest the hand hangs low
  CHECK(std::abs(tp.positions(hv, 1) - tp.positions(sv, 1)) < 0.08);  // in a T-pose it is level with the shoulder
  CHECK(tp.inverted < 50);
  CHECK(mesh::surface_area(tp.positions, tris) == Approx(mesh::surface_area(body, tris)).epsilon(0.05));
}

TEST_CASE("poses: BVH errors name the file and line, bones the skeleton lacks are refused when the pose turns them", "[transfer][data]") {
  auto& model = test::makehuman();
  CHECK_THROWS_WITH(transfer::parse_bvh("HIERARCHY\nROOT root\n{\n OFFSET 0 0 0\n CHANNELS 3 Xrotation Yrotation Zrotation\n}\n", "p.bvh"),
                    Contains("p.bvh:6: expected MOTION"));
  CHECK_THROWS_WITH(transfer::parse_bvh("HIERARCHY\nROOT root\n{\n OFFSET 0 0 x\n", "p.bvh"), Contains("p.bvh:4: 'x' is not a number"));
  const std::string one_bone = "HIERARCHY\nROOT tail_fin\n{\n OFFSET 0 0 0\n CHANNELS 3 Xrotation Yrotation Zrotation\n}\nMOTION\nFrames: 1\nFrame Time: 0.04\n";
  CHECK_THROWS_WITH(transfer::parse_bvh(one_bone + "10 0 0\n", "p.bvh", 1), Contains("no frame 1"));
  const transfer::Pose turned = transfer::parse_bvh(one_bone + "10 0 0\n", "p.bvh");
  CHECK_THROWS_WITH(transfer::pose_rotations(turned, model.skeleton(), "p.bvh"), Contains("tail_fin"));
  const transfer::Pose still = transfer::parse_bvh(one_bone + "0 0 0\n", "p.bvh");
  CHECK_NOTHROW(transfer::pose_rotations(still, model.skeleton(), "p.bvh"));  // named but left at rest
  const mesh::Points small = test::unit_cube().positions;
  CHECK_THROWS_WITH(transfer::repose(small, still, "p.bvh", model.skeleton(), model.skin_weights(), transfer::default_joint_regressor()),
                    Contains("template topology"));
}

TEST_CASE("glTF: a skinned, textured body passes the Khronos validator with no errors", "[transfer][data][gltf]") {
  // Where ./run installs it (the build folder's npm/), unless BODYSPACE_GLTF_VALIDATOR says
  // otherwise: plain ctest in the build folder finds it too.
  const char* from_env = std::getenv("BODYSPACE_GLTF_VALIDATOR");
  const std::string validator = from_env ? from_env : BODYSPACE_BINARY_DIR "/npm/node_modules";
  INFO("./run check (or test) installs the validator (npm gltf-validator) into " BODYSPACE_BINARY_DIR "/npm; looked in " + validator);
  REQUIRE(std::filesystem::exists(validator + "/gltf-validator/package.json"));
  auto& model = test::makehuman();
  test::TempDir dir;
  const auto& t = model.body_template();
  Image checker(256, 256);
  for (int y = 0; y < 256; ++y)
    for (int x = 0; x < 256; ++x) checker.at(x, y) = ((x / 32 + y / 32) % 2) ? Rgb{230, 230, 230} : Rgb{40, 60, 160};
  transfer::write_glb(transfer::makehuman_gltf_body(model, t.mesh.positions, encode_png(checker, "checker")), dir / "textured.glb");
  transfer::write_glb(transfer::makehuman_gltf_body(model, t.mesh.positions), dir / "plain.glb");
  const std::string cmd = "NODE_PATH=" + validator + " node " + std::string(BODYSPACE_SOURCE_DIR) + "/tests/gltf/validate.js " +
                          (dir / "textured.glb").string() + " " + (dir / "plain.glb").string() + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p);
  std::string out;
  char buf[512];
  while (fgets(buf, sizeof buf, p)) out += buf;
  const int status = pclose(p);
  INFO(out);
  CHECK(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
  CHECK_THAT(out, Contains("textured.glb: 0 errors") && Contains("plain.glb: 0 errors"));
  CHECK_THROWS_WITH(transfer::makehuman_gltf_body(model, test::unit_cube().positions), Contains("template topology"));
}

TEST_CASE("texture transfer: a scan's checkerboard lands on the right squares, baking fills the UV islands", "[transfer][data]") {
  auto& model = test::makehuman();
  test::TempDir dir;
  const auto& t = model.body_template();
  body::PopulationOptions o;
  o.count = 1;
  o.seed = 11;
  body::Person person = body::draw_person(o, 0);
  mesh::Mesh truth = t.mesh;
  truth.positions = body::realise_person(model, person);
  mesh::write_mesh(truth, dir / "truth.ply");
  REQUIRE(test::run_cli("-q scan-sim " + (dir / "truth.ply").string() + " --seed 2 -o " + (dir / "scan").string()).code == 0);
  const mesh::Mesh scan = mesh::read_mesh(dir / "scan" / "scan.ply");
  // With the truth as the fit, the score measures the transfer alone.
  const transfer::VertexColors c = transfer::transfer_scan_colors(truth.positions, t.mesh.triangles, scan);
  const double seen = static_cast<double>(c.seen_count()) / t.vertex_count();
  const double score = transfer::checker_score(c, t.mesh.uvs, 8, t.seam_vertices);
  INFO("seen " << seen << ", checker score " << score);
  CHECK(seen > 0.7);
  CHECK(score > 0.96);  // measured 0.970: the fused scan blurs the squares' edges by a voxel or two
  const Image tex = transfer::bake_texture(c.colors, t.mesh.triangles, t.texcoords, t.corner_texcoords, 256);
  int coloured = 0;
  for (const Rgb& px : tex.pixels()) coloured += px.r || px.g || px.b;
  CHECK(coloured > 256 * 256 / 4);  // the islands cover a good part of the square
  CHECK_THROWS_WITH(transfer::bake_texture(c.colors, t.mesh.triangles, t.texcoords, t.corner_texcoords, 5), Contains("16 to 8192"));
  mesh::Mesh grey = scan;
  grey.colors.resize(0, 3);
  CHECK_THROWS_WITH(transfer::transfer_scan_colors(truth.positions, t.mesh.triangles, grey), Contains("no colours"));
  // The CLI: a texture that is not a PNG, a body not in template topology.
  test::write_text(dir / "not.png", "hello");
  CHECK_THAT(test::run_cli("convert " + (dir / "truth.ply").string() + " " + (dir / "x.glb").string() + " --texture " + (dir / "not.png").string()).output,
             Contains("not.png"));
  Image tiny(8, 8);
  write_png(tiny, dir / "tiny.png");
  CHECK_THAT(test::run_cli("convert " + (dir / "truth.ply").string() + " " + (dir / "x.glb").string() + " --texture " + (dir / "tiny.png").string()).output,
             Contains("16 to 8192 pixels"));
  // Body to body: the colours of one fitted body on another (the shared parameterisation).
  REQUIRE(test::run_cli("texture-transfer --scan " + (dir / "scan" / "scan.ply").string() + " --fitted " + (dir / "truth.ply").string() +
                        " --out " + (dir / "coloured.ply").string()).code == 0);
  const auto cube_from = test::run_cli("texture-transfer --from " + (dir / "not.png").string() + " --fitted " + (dir / "truth.ply").string() + " --out x.ply");
  CHECK(cube_from.code != 0);
  mesh::Mesh other = t.mesh;
  mesh::write_mesh(other, dir / "other.ply");
  REQUIRE(test::run_cli("texture-transfer --from " + (dir / "coloured.ply").string() + " --fitted " + (dir / "other.ply").string() + " --out " +
                        (dir / "other_coloured.ply").string()).code == 0);
  CHECK(mesh::read_mesh(dir / "other_coloured.ply").colors == mesh::read_mesh(dir / "coloured.ply").colors);
  mesh::write_mesh(test::unit_cube(), dir / "cube.ply");
  CHECK_THAT(test::run_cli("texture-transfer --scan " + (dir / "scan" / "scan.ply").string() + " --fitted " + (dir / "cube.ply").string() +
                           " --out " + (dir / "o.ply").string()).output,
             Contains("template topology"));
}

TEST_CASE("render: the heat map carries its colour bar, the model sheet has a row a component", "[render][transfer]") {
  const mesh::Mesh s = test::icosphere(2, 0.5);
  mesh::Points moved = s.positions;
  moved.col(0) *= 1.02;
  render::ViewOptions o;
  o.height = 200;
  o.views = {render::View::front};
  const Image plain = render::render_bodies({s.positions}, s.triangles, o);
  const Image heat = render::error_heat_map(moved, s.positions, s.triangles, 20, o);
  CHECK(heat.width() > plain.width() + 50);
  CHECK(heat.height() == plain.height());
  // A grid: three bodies, two a row, one scale.
  const Image grid = render::render_grid({s.positions, moved, s.positions}, s.triangles, 2, o);
  CHECK(grid.height() == 2 * plain.height());
  CHECK(grid.width() >= 2 * plain.width() - 2);
  const mesh::Colors c = render::value_colors((Eigen::VectorXd(3) << 0, 10, 40).finished(), 20);
  CHECK(int(c(0, 2)) > int(c(0, 0)));  // low values blue
  CHECK(int(c(2, 0)) > int(c(2, 2)));  // beyond the top red
  body::ShapeModel m;
  m.mean = Eigen::Map<const Eigen::VectorXd>(s.positions.data(), s.positions.size());
  m.components = Eigen::MatrixXd::Zero(m.mean.size(), 2);
  m.components(0, 0) = 1;
  m.components(4, 1) = 1;
  m.variances = Eigen::Vector2d(1e-4, 1e-4);
  const Image sheet = render::model_sheet(m, s.triangles, 5, 3, 100);
  CHECK(sheet.height() == 200);  // two components, though five were asked for
}

TEST_CASE("transfer commands: repose, convert, export --subject X.glb, render --errors-against and --model", "[transfer][cli][data]") {
  test::TempDir dir;
  const std::string d = dir.path().string();
  REQUIRE(test::run_cli("-q makehuman -n 6 --seed 8 --no-table -o " + d + "/pop").code == 0);
  REQUIRE(test::run_cli("-q import " + d + "/b.bodydb --create --manifest " + d + "/pop/manifest.csv").code == 0);
  const std::string body = d + "/pop/bodies/mh8_0001.ply";
  const auto posed = test::run_cli("repose " + body + " --pose " + (poses() / "tpose.bvh").string() + " --out " + d + "/t.ply");
  CHECK(posed.code == 0);
  CHECK_THAT(posed.output, Contains("triangles turned inside out"));
  CHECK(mesh::read_mesh(d + "/t.ply").vertex_count() == 13380);
  test::write_text(dir / "bad.bvh", "HIERARCHY\nROOT root\n{\n OFFSET 0 0 0\n CHANNELS 3 Xrotation Yrotation Zrotation\n}\nMOTION\nFrames: 1\nFrame Time: 1\n");
  const auto short_motion = test::run_cli("repose " + body + " --pose " + d + "/bad.bvh --out " + d + "/x.ply");
  CHECK(short_motion.code != 0);
  CHECK_THAT(short_motion.output, Contains("bad.bvh:") && Contains("too few values"));
  CHECK(test::run_cli("convert " + body + " " + d + "/b.glb").code == 0);
  CHECK(std::filesystem::file_size(d + "/b.glb") > 100000);
  CHECK(test::run_cli("export " + d + "/b.bodydb --subject mh8_0002 --out " + d + "/s.glb").code == 0);
  CHECK(read_file(d + "/s.glb").rfind("glTF", 0) == 0);
  CHECK(test::run_cli("render " + d + "/t.ply --errors-against " + body + " --out " + d + "/heat.png").code == 0);
  CHECK(test::run_cli("query " + d + "/b.bodydb \"CREATE MODEL m OPTIONS (components = 3) AS SELECT * FROM bodies\"").code == 0);
  const auto sheet = test::run_cli("render --db " + d + "/b.bodydb --model m --height 400 --out " + d + "/sheet.png");
  CHECK(sheet.code == 0);
  CHECK(read_png(d + "/sheet.png").height() == 3 * 200);
  CHECK_THAT(test::run_cli("render --model m --out " + d + "/x.png").output, Contains("need --db"));
}
