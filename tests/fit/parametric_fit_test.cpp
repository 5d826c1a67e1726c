// The template fit with MakeHuman's shape space as its first stage (`bodyspace fit --prior
// makehuman`, app/parametric_fit.h), on a person of the other generator (local modifiers that
// neither the space nor the project's population contains): what docs/performance.md states
// from bench_bias (the template fit 6.1-6.2 mm, MakeHuman's space then the registration
// 3.4-3.5 mm, seed 9100; this person is of seed 9300, which nothing was tuned on).
#include <catch2/catch.hpp>

#include "body/other_generator.h"
#include "helpers.h"
#include "mesh/mesh_file.h"
#include "scan/scan_files.h"
#include "scan/virtual_scanner.h"

using namespace bodyspace;

namespace {
double mean_error_mm(const std::filesystem::path& fitted, const mesh::Points& truth) {
  return 1000 * (mesh::read_mesh(fitted).positions - truth).rowwise().norm().mean();
}
}  // namespace

TEST_CASE("fit --prior makehuman: MakeHuman's shape space first takes a third off the template fit's error", "[fit][cli][data]") {
  auto& model = test::makehuman();
  body::OtherPersonOptions po;
  po.seed = 9300;
  po.turn = false;
  const body::OtherPerson person = body::draw_other_person(model, po, 0);
  scan::ScanOptions so;
  so.set_seed(9301);
  const scan::Scan s = scan::scan_body(person.truth, model.body_template(), scan::ScanTexture::checkerboard(), so);
  const test::TempDir dir;
  scan::write_scan(s, so, dir.path(), "other generator 9300/0", "checkerboard");
  const std::string in = "--scan " + (dir / "scan.ply").string() + " --markers " + (dir / "markers.csv").string();
  const auto templ = test::run_cli("fit " + in + " -o " + (dir / "template.ply").string());
  REQUIRE(templ.code == 0);
  const auto para = test::run_cli("fit " + in + " --prior makehuman --sex " + std::string(1, person.sex) + " -o " + (dir / "parametric.ply").string());
  REQUIRE(para.code == 0);
  CHECK(para.output.find("fitted in MakeHuman's shape space (" + std::string(person.sex == 'F' ? "women" : "men") + ")") != std::string::npos);
  const double e_template = mean_error_mm(dir / "template.ply", person.truth), e_para = mean_error_mm(dir / "parametric.ply", person.truth);
  INFO("template fit " << e_template << " mm, with MakeHuman's space first " << e_para << " mm");
  CHECK(e_para < 3.3);  // 2.71 mm measured (the template fit 5.95)
  CHECK(e_para < 0.67 * e_template);
}

TEST_CASE("fit --prior makehuman: what it cannot do is said", "[fit][cli][data]") {
  const test::TempDir dir;
  const test::ScannedPerson c = test::bench_scanned_person(501, true, 2);
  scan::write_scan(c.scan, {}, dir.path(), "bench person 501", "checkerboard");
  const std::string in = "--scan " + (dir / "scan.ply").string() + " --markers " + (dir / "markers.csv").string();
  const auto no_prior = test::run_cli("fit " + in + " --sex F -o " + (dir / "x.ply").string());
  CHECK(no_prior.code != 0);
  CHECK(no_prior.output.find("--sex is the space of --prior makehuman") != std::string::npos);
  const auto no_markers = test::run_cli("fit --scan " + (dir / "scan.ply").string() + " --no-markers --prior makehuman -o " + (dir / "x.ply").string());
  CHECK(no_markers.code != 0);
  CHECK(no_markers.output.find("leave out --no-markers") != std::string::npos);
  const auto other = test::run_cli("fit " + in + " --prior makehuman --template " + (dir / "scan.ply").string() + " -o " + (dir / "x.ply").string());
  CHECK(other.code != 0);
  CHECK(other.output.find("leave out --template") != std::string::npos);
  // A scan in millimetres is told as the registration tells it, before any space is built.
  mesh::Mesh in_mm = mesh::read_mesh(dir / "scan.ply");
  in_mm.positions *= 1000;
  mesh::write_mesh(in_mm, dir / "scan_mm.ply");
  const auto mm = test::run_cli("fit --scan " + (dir / "scan_mm.ply").string() + " --markers " + (dir / "markers.csv").string() +
                                " --prior makehuman -o " + (dir / "x.ply").string());
  CHECK(mm.code != 0);
  CHECK(mm.output.find("looks like millimetres") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir / "x.ply"));
}
