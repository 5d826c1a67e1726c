#include <catch2/catch.hpp>

#include <Eigen/Geometry>

#include "body/skeleton.h"
#include "common/errors.h"
#include "helpers.h"

using namespace bodyspace;
using Catch::Matchers::Contains;

TEST_CASE("skin weights are normalised and cover the body", "[body][skeleton][data]") {
  const auto& model = test::makehuman();
  const body::SkinWeights& w = model.skin_weights();
  REQUIRE(w.vertex_count() == model.base_vertex_count());
  int unweighted_body = 0;
  for (int v = 0; v < model.body_template().vertex_count(); ++v) {
    double sum = 0;
    for (int k = w.offsets[static_cast<size_t>(v)]; k < w.offsets[static_cast<size_t>(v) + 1]; ++k) sum += w.weight[static_cast<size_t>(k)];
    if (sum == 0) ++unweighted_body;
    else CHECK(sum == Approx(1.0));
  }
  CHECK(unweighted_body == 0);
}

TEST_CASE("skinning with identity rotations leaves the body unchanged", "[body][skeleton][data]") {
  const auto& model = test::makehuman();
  const auto& sk = model.skeleton();
  const auto rest = body::bone_positions(sk, model.base_positions());
  std::vector<Eigen::Matrix3d> rot(sk.bones.size(), Eigen::Matrix3d::Identity());
  const auto posed = body::skin(sk, model.skin_weights(), rest, rot, model.base_positions());
  CHECK((posed - model.base_positions()).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("bending the left elbow moves the left hand about the elbow and nothing on the right", "[body][skeleton][data]") {
  const auto& model = test::makehuman();
  const auto& sk = model.skeleton();
  const auto rest = body::bone_positions(sk, model.base_positions());
  std::vector<Eigen::Matrix3d> rot(sk.bones.size(), Eigen::Matrix3d::Identity());
  const int elbow = sk.bone_index("lowerarm01.L");
  REQUIRE(elbow >= 0);
  rot[static_cast<size_t>(elbow)] = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const auto posed = body::skin(sk, model.skin_weights(), rest, rot, model.base_positions());
  const auto& lm = model.body_template();
  const int finger = lm.landmarks[static_cast<size_t>(lm.landmark_index("dactylion_l"))].vertex;
  const int other = lm.landmarks[static_cast<size_t>(lm.landmark_index("dactylion_r"))].vertex;
  const Eigen::Vector3d e = rest.heads.row(elbow).transpose();
  const Eigen::Vector3d before = model.base_positions().row(finger).transpose(), after = posed.row(finger).transpose();
  CHECK((after - before).norm() > 0.05);                            // the hand moved
  CHECK((after - e).norm() == Approx((before - e).norm()).epsilon(0.02));  // ...on a circle about the elbow
  CHECK(posed.row(other) == model.base_positions().row(other));  // the right hand did not
}

TEST_CASE("malformed skeleton files name the file and the bone or joint", "[body][skeleton][errors]") {
  test::TempDir dir;
  test::write_text(dir / "a.mhskel", R"({"bones": {"root": {"head": "j0", "tail": "j1", "parent": null}}, "joints": {"j0": [0], "j1": [99]}})");
  CHECK_THROWS_WITH(body::read_skeleton(dir / "a.mhskel", 10), Contains("a.mhskel") && Contains("'j1'") && Contains("99"));
  test::write_text(dir / "b.mhskel", R"({"bones": {"arm": {"head": "j0", "tail": "j0", "parent": "torso"}}, "joints": {"j0": [0]}})");
  CHECK_THROWS_WITH(body::read_skeleton(dir / "b.mhskel", 10), Contains("'arm'") && Contains("'torso'"));
  test::write_text(dir / "c.mhskel", R"({"bones": {"arm": {"head": "jx", "tail": "j0"}}, "joints": {"j0": [0]}})");
  CHECK_THROWS_WITH(body::read_skeleton(dir / "c.mhskel", 10), Contains("'jx'"));
  test::write_text(dir / "d.mhskel", "{\"bones\": ");
  CHECK_THROWS_WITH(body::read_skeleton(dir / "d.mhskel", 10), Contains("d.mhskel") && Contains("not valid JSON"));
  test::write_text(dir / "ok.mhskel", R"({"bones": {"root": {"head": "j0", "tail": "j1", "parent": null}}, "joints": {"j0": [0], "j1": [1]}})");
  const auto sk = body::read_skeleton(dir / "ok.mhskel", 10);
  test::write_text(dir / "w.mhw", R"({"weights": {"ghost": [[0, 1.0]]}})");
  CHECK_THROWS_WITH(body::read_skin_weights(dir / "w.mhw", sk, 10), Contains("'ghost'"));
  test::write_text(dir / "v.mhw", R"({"weights": {"root": [[12, 1.0]]}})");
  CHECK_THROWS_WITH(body::read_skin_weights(dir / "v.mhw", sk, 10), Contains("vertex 12"));
}
