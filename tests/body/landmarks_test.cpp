#include <catch2/catch.hpp>

#include <map>

#include "body/landmarks.h"
#include "common/embedded.h"
#include "common/errors.h"
#include "helpers.h"
#include "mesh/geometry.h"

using namespace bodyspace;
using Catch::Matchers::Contains;

namespace {
enum class Facing { front, back, up, down, lateral, medial, any };
struct Expect {
  double lo, hi;  // height above the floor as a fraction of stature
  Facing facing;
};
// Where each landmark must be, from anatomy (not from the rules): height band and the
// way the surface faces there. Paired names (without _l/_r) apply to both sides.
const std::map<std::string, Expect>& expectations() {
  static const std::map<std::string, Expect> e = {
      {"top_of_head", {0.98, 1.0, Facing::up}},       {"opisthocranion", {0.90, 0.96, Facing::back}},
      {"glabella", {0.92, 0.96, Facing::front}},      {"sellion", {0.91, 0.94, Facing::front}},
      {"pronasale", {0.89, 0.92, Facing::front}},     {"labrale_superius", {0.88, 0.91, Facing::front}},
      {"labrale_inferius", {0.87, 0.90, Facing::front}}, {"menton", {0.84, 0.88, Facing::down}},
      {"nuchale", {0.90, 0.94, Facing::back}},        {"cervicale", {0.80, 0.85, Facing::back}},
      {"suprasternale", {0.80, 0.84, Facing::front}}, {"substernale", {0.68, 0.76, Facing::front}},
      {"navel", {0.54, 0.62, Facing::front}},         {"waist_back", {0.56, 0.64, Facing::back}},
      {"rib10_midspine", {0.58, 0.68, Facing::back}}, {"sacrum", {0.49, 0.55, Facing::back}},
      {"crotch", {0.44, 0.49, Facing::down}},         {"pubis", {0.46, 0.51, Facing::front}},
      {"tragion", {0.90, 0.94, Facing::lateral}},     {"ectocanthus", {0.91, 0.94, Facing::lateral}},
      {"infraorbitale", {0.90, 0.93, Facing::front}}, {"zygion", {0.89, 0.92, Facing::lateral}},
      {"gonion", {0.86, 0.90, Facing::lateral}},      {"neck_side", {0.83, 0.86, Facing::lateral}},
      {"clavicale", {0.80, 0.83, Facing::front}},     {"acromion", {0.81, 0.84, Facing::up}},
      {"shoulder_lateral", {0.79, 0.82, Facing::lateral}}, {"axilla_front", {0.77, 0.80, Facing::front}},
      {"axilla_back", {0.77, 0.80, Facing::back}},    {"thelion", {0.70, 0.74, Facing::front}},
      {"scapula_inferior", {0.74, 0.78, Facing::back}}, {"rib10_lateral", {0.57, 0.62, Facing::lateral}},
      {"biceps", {0.72, 0.76, Facing::front}},        {"triceps", {0.73, 0.77, Facing::back}},
      {"humeral_lateral_epicondyle", {0.69, 0.72, Facing::lateral}},
      {"humeral_medial_epicondyle", {0.68, 0.71, Facing::medial}},
      {"olecranon", {0.69, 0.72, Facing::back}},      {"forearm_front", {0.66, 0.69, Facing::front}},
      {"radial_styloid", {0.62, 0.66, Facing::any}},  {"ulnar_styloid", {0.60, 0.64, Facing::back}},
      {"metacarpal_2", {0.60, 0.64, Facing::any}},    {"metacarpal_5", {0.57, 0.61, Facing::lateral}},
      {"dactylion", {0.55, 0.59, Facing::down}},      {"thumb_tip", {0.59, 0.63, Facing::front}},
      {"iliocristale", {0.59, 0.63, Facing::lateral}}, {"asis", {0.55, 0.59, Facing::front}},
      {"psis", {0.54, 0.58, Facing::back}},           {"trochanterion", {0.44, 0.48, Facing::lateral}},
      {"buttock", {0.50, 0.55, Facing::back}},        {"gluteal_fold", {0.40, 0.45, Facing::back}},
      {"thigh_front", {0.35, 0.40, Facing::front}},   {"thigh_back", {0.37, 0.42, Facing::back}},
      {"patella", {0.26, 0.31, Facing::front}},       {"femoral_lateral_epicondyle", {0.24, 0.28, Facing::lateral}},
      {"femoral_medial_epicondyle", {0.26, 0.30, Facing::medial}}, {"popliteal", {0.25, 0.29, Facing::back}},
      {"tibiale", {0.21, 0.25, Facing::front}},       {"calf", {0.14, 0.19, Facing::back}},
      {"lateral_malleolus", {0.03, 0.06, Facing::lateral}}, {"medial_malleolus", {0.03, 0.06, Facing::medial}},
      {"sphyrion", {0.01, 0.04, Facing::medial}},     {"pternion", {0.0, 0.03, Facing::back}},
      {"heel_bottom", {0.0, 0.01, Facing::down}},     {"metatarsal_1", {0.0, 0.03, Facing::medial}},
      {"metatarsal_5", {0.0, 0.03, Facing::lateral}}, {"toe_tip", {0.0, 0.02, Facing::front}},
      {"instep", {0.04, 0.08, Facing::front}},
  };
  return e;
}
}  // namespace

TEST_CASE("the landmark set has at least 70 named landmarks on valid vertices", "[body][landmarks][data]") {
  const body::Template& t = test::makehuman().body_template();
  CHECK(t.landmarks.size() >= 70);
  for (const auto& l : t.landmarks) {
    CHECK(l.vertex >= 0);
    CHECK(l.vertex < t.vertex_count());
    CHECK(!l.description.empty());
  }
  CHECK(t.landmark_index("sellion") >= 0);
  CHECK(t.landmark_index("acromion_r") >= 0);
  CHECK(t.landmark_index("nonexistent") == -1);
}

TEST_CASE("data/landmarks.csv is what the documented rules derive", "[body][landmarks][data]") {
  const body::Template& t = test::makehuman().body_template();
  const auto rules = body::parse_landmark_rules(embedded::landmark_rules_csv(), "data/landmark_rules.csv");
  const auto derived = body::derive_landmarks(rules, t.mesh.positions, t.rest_bone_heads, t.rest_bone_tails);
  REQUIRE(derived.size() == t.landmarks.size());
  for (size_t i = 0; i < derived.size(); ++i) {
    INFO(derived[i].name);
    CHECK(derived[i].name == t.landmarks[i].name);
    CHECK(derived[i].vertex == t.landmarks[i].vertex);
  }
}

TEST_CASE("each landmark lies where its name says", "[body][landmarks][data]") {
  const body::Template& t = test::makehuman().body_template();
  const auto normals = mesh::vertex_normals(t.mesh.positions, t.mesh.triangles);
  const auto box = mesh::bounding_box(t.mesh.positions);
  int checked = 0;
  for (const auto& l : t.landmarks) {
    INFO(l.name);
    const bool left = l.name.size() > 2 && l.name.substr(l.name.size() - 2) == "_l";
    const bool right = l.name.size() > 2 && l.name.substr(l.name.size() - 2) == "_r";
    const std::string base = left || right ? l.name.substr(0, l.name.size() - 2) : l.name;
    const auto it = expectations().find(base);
    REQUIRE(it != expectations().end());
    const Eigen::Vector3d p = t.mesh.positions.row(l.vertex).transpose();
    const Eigen::Vector3d n = normals.row(l.vertex).transpose();
    // Side: the subject's left is +x.
    if (left) CHECK(p(0) > 0.01);
    if (right) CHECK(p(0) < -0.01);
    if (!left && !right) CHECK(std::abs(p(0)) < 1e-3);
    const double h = (p(1) - box.min(1)) / box.extent()(1);
    CHECK(h >= it->second.lo);
    CHECK(h <= it->second.hi);
    const double outward = left ? n(0) : -n(0);
    switch (it->second.facing) {
      case Facing::front: CHECK(n(2) > 0.3); break;
      case Facing::back: CHECK(n(2) < -0.3); break;
      case Facing::up: CHECK(n(1) > 0.5); break;
      case Facing::down: CHECK(n(1) < -0.5); break;
      case Facing::lateral: CHECK(outward > 0.5); break;
      case Facing::medial: CHECK(outward < -0.5); break;
      case Facing::any: break;
    }
    ++checked;
  }
  CHECK(checked == static_cast<int>(t.landmarks.size()));
}

TEST_CASE("left and right landmarks mirror each other", "[body][landmarks][data]") {
  const body::Template& t = test::makehuman().body_template();
  int pairs = 0;
  for (const auto& l : t.landmarks) {
    if (l.name.size() < 3 || l.name.substr(l.name.size() - 2) != "_l") continue;
    const int r = t.landmark_index(l.name.substr(0, l.name.size() - 2) + "_r");
    REQUIRE(r >= 0);
    Eigen::Vector3d a = t.mesh.positions.row(l.vertex).transpose();
    const Eigen::Vector3d b = t.mesh.positions.row(t.landmarks[static_cast<size_t>(r)].vertex).transpose();
    a(0) = -a(0);
    INFO(l.name);
    CHECK((a - b).norm() < 0.005);
    ++pairs;
  }
  CHECK(pairs >= 30);
}

TEST_CASE("landmark files with errors name the line", "[body][landmarks][errors]") {
  CHECK_THROWS_WITH(body::parse_landmarks("name,vertex,description\na,5,x\nb,500,y\n", "l.csv", 100),
                    Contains("l.csv:3") && Contains("vertex 500"));
  CHECK_THROWS_WITH(body::parse_landmarks("name,vertex,description\na,5,x\na,6,y\n", "d.csv", 100),
                    Contains("d.csv:3") && Contains("duplicate"));
  CHECK_THROWS_WITH(body::parse_landmarks("name,vertex,description\na,five,x\n", "n.csv", 100), Contains("n.csv:2"));
  CHECK_THROWS_WITH(body::parse_landmarks("a,5,x\n", "h.csv", 100), Contains("h.csv:1") && Contains("header"));
  CHECK_THROWS_WITH(body::parse_landmark_rules("h\nx,Q,a,1 0 0,0.1,d\n", "r.csv"), Contains("r.csv:2") && Contains("M or LR"));
  CHECK_THROWS_WITH(body::parse_landmark_rules("h\nx,M,a,1 0 0,-1,d\n", "r.csv"), Contains("radius_m"));
  const body::Template& t = test::makehuman().body_template();
  const auto bad = body::parse_landmark_rules("h\nx,M,nobone:head,1 0 0,0.1,d\n", "r.csv");
  CHECK_THROWS_WITH(body::derive_landmarks(bad, t.mesh.positions, t.rest_bone_heads, t.rest_bone_tails),
                    Contains("'x'") && Contains("unknown bone 'nobone'"));
}
