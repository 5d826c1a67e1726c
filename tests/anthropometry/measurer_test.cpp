// The measurement set on MakeHuman bodies: every measurement taken, in an anatomy's order;
// the same values wherever the body stands and wherever its vertices slide along its skin
// (the levels come from the shape); each path drawn where its value was measured; and bad
// input refused naming the measurement, the landmark or the body.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "anthropometry/measurer.h"
#include "body/population.h"
#include "common/errors.h"
#include "helpers.h"
#include "mesh/geometry.h"

using namespace bodyspace;
using namespace bodyspace::anthropometry;
using Catch::Matchers::Contains;

namespace {

const Measurer& measurer() {
  static const Measurer m = makehuman_measurer(test::makehuman().body_template().mesh.triangles, test::makehuman().body_template().landmarks);
  return m;
}

double value(const std::vector<double>& all, const std::string& name) {
  const auto& defs = measurer().definitions();
  for (std::size_t i = 0; i < defs.size(); ++i)
    if (defs[i].name == name) return all[i];
  FAIL("no " << name);
  return 0;
}

mesh::Points drawn(std::uint64_t seed, body::SexChoice sex) {
  body::PopulationOptions po;
  po.seed = seed;
  po.sex = sex;
  body::Person p = body::draw_person(po, 0);
  return body::realise_person(test::makehuman(), p);
}

void check_anatomy(const std::vector<double>& m, const mesh::Points& body) {
  for (std::size_t i = 0; i < m.size(); ++i) CHECK(std::isfinite(m[i]));
  CHECK(value(m, "stature") == Approx(body.col(1).maxCoeff() - body.col(1).minCoeff()).margin(1e-12));
  // Heights, top to bottom.
  CHECK(value(m, "stature") > value(m, "cervicale_height"));
  CHECK(value(m, "cervicale_height") > value(m, "waist_height"));
  // The cervicale (C7) lies above the shoulders: at 0.864 of stature and the acromion at 0.818
  // on average in ANSUR II; a cervicale taken on the upper back's slope came out below them.
  CHECK(value(m, "cervicale_height") > value(m, "acromion_height") + 0.02);
  CHECK(value(m, "cervicale_height") / value(m, "stature") == Approx(0.864).margin(0.02));
  CHECK(value(m, "acromion_height") > value(m, "waist_height"));
  CHECK(value(m, "waist_height") > value(m, "hip_height"));
  CHECK(value(m, "hip_height") > value(m, "crotch_height"));
  CHECK(value(m, "crotch_height") > value(m, "knee_height"));
  CHECK(value(m, "knee_height") > 0.2 * value(m, "stature"));
  // Girths in an anatomy's proportions.
  CHECK(value(m, "wrist_girth") < value(m, "ankle_girth"));
  CHECK(value(m, "ankle_girth") < value(m, "neck_girth"));
  CHECK(value(m, "neck_girth") < value(m, "head_girth"));
  CHECK(value(m, "elbow_girth") < value(m, "upper_arm_girth") + 0.02);
  CHECK(value(m, "waist_girth") < value(m, "hip_girth"));
  CHECK(value(m, "waist_girth") < value(m, "chest_girth"));
  CHECK(value(m, "thigh_girth") < value(m, "hip_girth"));
  CHECK(value(m, "calf_girth") < value(m, "thigh_girth"));
  CHECK(value(m, "underbust_girth") <= value(m, "chest_girth"));
  CHECK(value(m, "head_girth") == Approx(0.56).margin(0.06));
  // Lengths.
  CHECK(value(m, "shoulder_breadth") == Approx(0.36).margin(0.08));
  CHECK(value(m, "across_back") < value(m, "chest_girth") / 2);
  CHECK(value(m, "back_length") < value(m, "cervicale_height") - value(m, "waist_height") + 0.03);
  CHECK(value(m, "arm_length") == Approx(0.32 * value(m, "stature")).margin(0.06));
  CHECK(value(m, "crotch_length") > value(m, "hip_girth") / 2);
}

}  // namespace

TEST_CASE("the measurement set on the template and on drawn women and men", "[anthropometry][data]") {
  const mesh::Points& t = test::makehuman().body_template().mesh.positions;
  check_anatomy(measurer().measure_all(t), t);
  for (std::uint64_t seed : {11, 12}) {
    const mesh::Points b = drawn(seed, seed % 2 ? body::SexChoice::male : body::SexChoice::female);
    const auto m = measurer().measure_all(b);
    check_anatomy(m, b);
    // One by name (or alias) is the one of the whole set.
    CHECK(measurer().measure(b, "waist") == value(m, "waist_girth"));
    CHECK(measurer().measure(b, "inside_leg") == value(m, "crotch_height"));
  }
}

TEST_CASE("measurements follow the body's shape: moved, or its vertices slid along the skin, it measures the same", "[anthropometry][data]") {
  const mesh::Points b = drawn(21, body::SexChoice::female);
  const auto m = measurer().measure_all(b);
  // Standing elsewhere: the same values.
  const mesh::Points moved = b.rowwise() + Eigen::RowVector3d(0.3, 0.25, -0.4);
  const auto mm = measurer().measure_all(moved);
  // (to a tenth of a millimetre: the level searches see the coordinates' rounding)
  for (std::size_t i = 0; i < m.size(); ++i) CHECK(mm[i] == Approx(m[i]).margin(1e-4));
  // Every vertex slid up to 3 mm along the skin (its tangent plane): what a fit's vertices do.
  const mesh::Points normals = mesh::vertex_normals(b, test::makehuman().body_template().mesh.triangles);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.003, 0.003);
  mesh::Points slid = b;
  for (Eigen::Index v = 0; v < b.rows(); ++v) {
    Eigen::RowVector3d d(u(rng), u(rng), u(rng));
    d -= d.dot(normals.row(v)) * normals.row(v);
    slid.row(v) += d;
  }
  const auto ms = measurer().measure_all(slid);
  for (std::size_t i = 0; i < m.size(); ++i) {
    const std::string& name = measurer().definitions()[i].name;
    INFO(name);
    // The waist's level is the trunk's narrowest girth, a flat minimum: its girth hardly
    // moves, its level by a few millimetres (more with another compiler's rounding). What is
    // set from that level is allowed more: its height, the high hip (midway to the hip's),
    // the back length (down to it), and the crotch length (up to it at the front and back).
    const bool from_waist_level = name == "waist_height" || name == "high_hip_girth" || name == "back_length";
    CHECK(std::abs(ms[i] - m[i]) < (name == "crotch_length" ? 0.012 : from_waist_level ? 0.006 : 0.003));
  }
}

TEST_CASE("a measurement's path is drawn where it was taken", "[anthropometry][data]") {
  const mesh::Points b = drawn(31, body::SexChoice::male);
  const double floor = b.col(1).minCoeff();
  const Traced waist = measurer().trace(b, "waist_girth");
  REQUIRE(waist.paths.size() == 1);
  double length = 0;
  for (std::size_t i = 1; i < waist.paths[0].size(); ++i) length += (waist.paths[0][i] - waist.paths[0][i - 1]).norm();
  CHECK(length == Approx(waist.value).epsilon(1e-9));
  CHECK((waist.paths[0].front() - waist.paths[0].back()).norm() < 1e-12);  // closed
  const double height = measurer().measure(b, "waist_height");
  for (const auto& p : waist.paths[0]) CHECK(p.y() - floor == Approx(height).margin(1e-9));
  const Traced stature = measurer().trace(b, "stature");
  CHECK(stature.paths[0].back().y() - stature.paths[0].front().y() == Approx(stature.value).margin(1e-12));
}

TEST_CASE("measuring refuses unknown names, other topologies and templates without a definition's landmarks", "[anthropometry][data]") {
  const auto& t = test::makehuman().body_template();
  try {
    measurer().measure(t.mesh.positions, "collar");
    FAIL("measured");
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::usage);
    CHECK_THAT(e.what(), Contains("no measurement named 'collar'") && Contains("neck_girth"));
  }
  const mesh::Points fewer = t.mesh.positions.topRows(1000);
  try {
    measurer().measure_all(fewer);
    FAIL("measured");
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::input);
    CHECK_THAT(e.what(), Contains("a body of 1000 vertices") && Contains("13380"));
  }
  // A template whose landmarks lack the substernale: the chest (and the underbust, set below
  // it) cannot be taken; the rest can.
  std::vector<body::Landmark> landmarks;
  for (const auto& l : t.landmarks)
    if (l.name != "substernale") landmarks.push_back(l);
  const Measurer lacking(t.mesh.triangles, landmarks, transfer::default_joint_regressor());
  try {
    lacking.measure(t.mesh.positions, "chest_girth");
    FAIL("measured");
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::data);
    CHECK_THAT(e.what(), Contains("measurement 'chest_girth'") && Contains("needs the landmark 'substernale', which the template lacks"));
  }
  const auto all = lacking.measure_all(t.mesh.positions);
  const auto& defs = lacking.definitions();
  for (std::size_t i = 0; i < defs.size(); ++i) {
    INFO(defs[i].name);
    CHECK(std::isfinite(all[i]) == (defs[i].name != "chest_girth" && defs[i].name != "underbust_girth"));
  }
}
