#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>

#include "body/target.h"
#include "common/errors.h"
#include "common/file_util.h"
#include "helpers.h"

using namespace bodyspace;
using Catch::Matchers::Contains;

namespace {
// The raw text of base.obj's `v` line for a 0-based vertex id, as three numbers.
Eigen::Vector3d base_vertex_by_hand(const std::filesystem::path& obj, int id) {
  std::ifstream in(obj);
  int seen = 0;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("v ", 0) != 0) continue;
    if (seen++ == id) {
      std::istringstream ss(line.substr(2));
      Eigen::Vector3d v;
      ss >> v(0) >> v(1) >> v(2);
      return v;
    }
  }
  return Eigen::Vector3d::Constant(-1e9);
}
}  // namespace

TEST_CASE("a target moves a known vertex exactly as its file says", "[body][target][data]") {
  auto& model = test::makehuman();
  const auto dir = model.location().path;
  // The first offset line of measure-waist-circ-incr, read by hand.
  std::ifstream in(dir / "targets/measure/measure-waist-circ-incr.target");
  std::string line;
  while (std::getline(in, line) && (line.empty() || line[0] == '#')) {
  }
  std::istringstream ss(line);
  int id = -1;
  Eigen::Vector3d d;
  ss >> id >> d(0) >> d(1) >> d(2);
  REQUIRE(id >= 0);
  REQUIRE(d.norm() > 0);
  const Eigen::Vector3d base = base_vertex_by_hand(dir / "base.obj", id);
  const double w = 0.7;
  const Eigen::Vector3d expected = 0.1 * (base + w * d);

  mesh::Points p = model.base_positions();
  CHECK((p.row(id).transpose() - 0.1 * base).norm() < 1e-12);
  body::apply_target(*model.target("measure-waist-circ-incr"), w, p);
  CHECK((p.row(id).transpose() - expected).norm() < 1e-12);

  // The same through the model, on top of any macro shape: the difference is w * offset.
  body::MacroParameters macro;
  macro.gender = 0.2;
  macro.weight = 0.7;
  const auto plain = model.compose(macro);
  const auto with = model.compose(macro, {{"measure/measure-waist-circ-incr", w}});
  CHECK(((with.full.row(id) - plain.full.row(id)).transpose() - 0.1 * w * d).norm() < 1e-12);
  // Vertices the target does not list stay put.
  const auto& t = *model.target("measure-waist-circ-incr");
  std::vector<bool> listed(static_cast<size_t>(model.base_vertex_count()), false);
  for (int v : t.vertices) listed[static_cast<size_t>(v)] = true;
  int moved_unlisted = 0;
  for (int v = 0; v < model.base_vertex_count(); ++v)
    if (!listed[static_cast<size_t>(v)] && with.full.row(v) != plain.full.row(v)) ++moved_unlisted;
  CHECK(moved_unlisted == 0);
}

TEST_CASE("macro composition of a known vertex equals the hand sum of its targets", "[body][target][macro][data]") {
  auto& model = test::makehuman();
  body::MacroParameters macro;
  macro.gender = 1.0;
  macro.age = 0.5;
  macro.muscle = 1.0;
  macro.weight = 0.5;
  macro.height = 0.5;
  macro.proportions = 0.5;
  macro.african = 0.0;
  macro.asian = 0.0;
  macro.caucasian = 1.0;
  // At these values exactly two macro targets have weight 1 and all others 0.
  const auto composed = model.compose(macro);
  mesh::Points by_hand = model.base_positions();
  body::apply_target(*model.target("macrodetails/universal-male-young-maxmuscle-averageweight"), 1.0, by_hand);
  body::apply_target(*model.target("macrodetails/caucasian-male-young"), 1.0, by_hand);
  CHECK((composed.full - by_hand).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("target files with bad lines are refused with file and line", "[body][target][errors]") {
  CHECK_THROWS_WITH(body::parse_target("# c\n1 0 0 0\n99 0 .1 0\n", "t.target", 50),
                    Contains("t.target:3") && Contains("vertex id 99 does not exist"));
  CHECK_THROWS_WITH(body::parse_target("1 0 0\n", "short.target", 50), Contains("short.target:1") && Contains("three offsets"));
  CHECK_THROWS_WITH(body::parse_target("x 0 0 0\n", "x.target", 50), Contains("x.target:1"));
  CHECK_THROWS_WITH(body::parse_target("1 0 nan 0\n", "n.target", 50), Contains("n.target:1") && Contains("not finite"));
  CHECK_THROWS_WITH(body::parse_target("1 0 0 0 7\n", "extra.target", 50), Contains("unexpected text"));
  CHECK_THROWS_WITH(body::parse_target("-1 0 0 0\n", "neg.target", 50), Contains("does not exist"));
  const auto t = body::parse_target("3 .5 -.25 1\n", "ok.target", 50);
  REQUIRE(t.vertices == std::vector<int>{3});
  CHECK(t.offsets(0, 1) == Approx(-0.025));
}

TEST_CASE("asking for a target that does not exist names it", "[body][target][errors]") {
  CHECK_THROWS_WITH(test::makehuman().target("measure-wings-incr"), Contains("'measure-wings-incr'"));
}
