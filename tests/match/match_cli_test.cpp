// Pose in the shape space from the command line: pose-normalised models, scans of people who
// stand turned and posed imported with a model (with and without markers), users' own marker
// names, and the bad input each path refuses.
#include <catch2/catch.hpp>

#include <filesystem>
#include <map>
#include <stdexcept>
#include <sstream>

#include <nlohmann/json.hpp>

#include "app/model_actions.h"
#include "app/template_record.h"
#include "body/population.h"
#include "match/body_pose.h"
#include "model/shape_model.h"
#include "match/articulated_body.h"
#include "common/file_util.h"
#include "helpers.h"
#include "mesh/mesh_file.h"
#include "store/catalogue.h"
#include "store/database.h"
#include "store/models.h"

using namespace bodyspace;
using Catch::Matchers::Contains;

namespace {
double compactness_at(const std::string& db, const std::string& model, size_t k) {
  const auto r = test::run_cli("model show " + db + " " + model + " --json");
  REQUIRE(r.code == 0);
  return nlohmann::json::parse(r.output).at("compactness").at(k - 1).get<double>();
}

// The cases below share one fixture, made once a build: 30 posed men imported, the 'unposed'
// model of them (12 components), and a newcomer (seed 77) who stands turned by 150 degrees, off
// centre and posed, scanned (new/scan: scan.ply, markers.csv, placed_body.ply, the truth).
void make_posed_men(const std::filesystem::path& dir) {
  const std::string pop = (dir / "pop").string(), db = (dir / "b.bodydb").string(), newcomer = (dir / "new").string();
  auto must = [](const test::CliResult& r, const char* what) {
    if (r.code != 0) throw std::runtime_error(std::string("fixture: ") + what + ": " + r.output);
  };
  must(test::run_cli("-q makehuman -n 30 --seed 3 --sex M --pose-deg 10 --no-table -o " + pop), "makehuman");
  must(test::run_cli("-q import " + db + " --create --manifest " + pop + "/manifest.csv"), "import");
  must(test::run_cli("-q model build " + db + " unposed --components 12"), "model build");
  must(test::run_cli("-q makehuman -n 1 --seed 77 --sex M --pose-deg 12 --no-table -o " + newcomer), "makehuman");
  must(test::run_cli("-q scan-sim " + newcomer + "/bodies/mh77_0001.ply --seed 4 --turn-deg 150 --shift 0.2,-0.1 -o " + newcomer + "/scan"),
       "scan-sim");
}

// A copy of the fixture for a test that writes to it.
struct PosedMen {
  test::TempDir dir;
  std::string db;
  std::string newcomer;
  PosedMen() {
    const std::filesystem::path cache = test::cached_fixture("posed-men", make_posed_men);
    std::filesystem::copy(cache, dir.path(), std::filesystem::copy_options::recursive);
    db = (dir / "b.bodydb").string();
    newcomer = (dir / "new").string();
  }
  double error_to_truth_m(const mesh::Points& body) const {
    return (body - mesh::read_mesh(dir / "new" / "scan" / "placed_body.ply").positions).rowwise().norm().mean();
  }
};
}  // namespace

TEST_CASE("pose-normalised models: stance leaves the components, and the default count comes from generalisation", "[match][cli][data]") {
  const PosedMen f;
  const store::Connection c = store::open_database(f.db, false);
  CHECK(c.scalar("SELECT count(*) FROM fit_poses WHERE max_angle_deg BETWEEN 1 AND 40") == 30);
  // Unposed (the default, the fixture's) against as fitted, from the same fits.
  CHECK_THAT(test::run_cli("model show " + f.db + " unposed").output, Contains("unposed to the template's rest pose"));
  REQUIRE(test::run_cli("model build " + f.db + " posed --components 12 --pose as-fitted").code == 0);
  CHECK_THAT(test::run_cli("model show " + f.db + " posed").output, Contains("as fitted"));
  const double unposed10 = compactness_at(f.db, "unposed", 10), posed10 = compactness_at(f.db, "posed", 10);
  INFO("compactness at 10: unposed " << unposed10 << ", as fitted " << posed10);
  CHECK(unposed10 > posed10);
  const auto chosen = test::run_cli("model build " + f.db + " auto");
  REQUIRE(chosen.code == 0);
  CHECK_THAT(chosen.output, Contains("leave-one-out generalisation") && Contains("within 1 mm or 5 %"));
}

TEST_CASE("scans imported with a model: markerless to 3 mm, a row with markers needs none, a shard reads the survey's model", "[match][cli][data]") {
  const PosedMen f;
  test::write_text(f.dir / "scans.csv",
                   "subject,sex,age_years,height_m,weight_kg,scan,markers\n"
                   "bare,M,40,1.8,80,new/scan/scan.ply,\n"
                   "marked,M,40,1.8,80,new/scan/scan.ply,new/scan/markers.csv\n");
  // Without a model, the row with markers is fitted (the registration needs none) and the bare one fails by line.
  const auto no_model = test::run_cli("-q import " + f.db + " --manifest " + (f.dir / "scans.csv").string());
  CHECK(no_model.code != 0);
  CHECK_THAT(no_model.output, Contains("imported 1") && Contains("scans.csv:2") && Contains("a scan without markers needs a model"));
  const auto unknown_model = test::run_cli("-q import " + f.db + " --model nosuch --manifest " + (f.dir / "scans.csv").string());
  CHECK(unknown_model.code != 0);
  CHECK_THAT(unknown_model.output, Contains("no model named 'nosuch'"));
  const auto imported = test::run_cli("-q import " + f.db + " --model unposed --manifest " + (f.dir / "scans.csv").string());
  REQUIRE(imported.code == 0);
  CHECK_THAT(imported.output, Contains("imported 1") && Contains("skipped 1"));
  const store::Connection after = store::open_database(f.db, false);
  CHECK(after.scalar("SELECT count(*) FROM fits f JOIN subjects s ON s.id = f.subject_id WHERE s.external_id = 'bare' AND "
                     "f.method = 'fit:markerless:unposed' AND abs(json_extract(f.metrics, '$.yaw_deg')) > 0") == 1);
  store::CodecCache codecs(after);
  const double error = f.error_to_truth_m(store::load_fit_positions(
      after, codecs, after.scalar("SELECT f.id FROM fits f JOIN subjects s ON s.id = f.subject_id WHERE s.external_id = 'bare'")));
  // docs: with a model of the same generator's truth, markerless matching with pose to 2.5 mm (2.4 here).
  INFO("markerless import: mean vertex error " << error * 1000 << " mm");
  CHECK(error < 0.003);
  // A shard on a cluster node fits with the survey's model read from the survey's database:
  // the same fit, byte for byte.
  test::write_text(f.dir / "bare.csv", "subject,sex,age_years,height_m,weight_kg,scan,markers\nbare,M,40,1.8,80,new/scan/scan.ply,\n");
  const std::string shard = (f.dir / "shard.bodydb").string();
  const auto unknown = test::run_cli("-q import " + shard + " --create --model nosuch --models-from " + f.db + " --manifest " +
                                     (f.dir / "bare.csv").string());
  CHECK(unknown.code != 0);
  CHECK_THAT(unknown.output, Contains("no model named 'nosuch'"));
  const auto from = test::run_cli("-q import " + shard + " --model unposed --models-from " + f.db + " --manifest " + (f.dir / "bare.csv").string());
  INFO(from.output);
  REQUIRE(from.code == 0);
  const std::string blob = "SELECT hex(f.positions) FROM fits f JOIN subjects s ON s.id = f.subject_id WHERE s.external_id = 'bare'";
  CHECK(test::scalar_text(shard, blob) == test::scalar_text(f.db, blob));
  CHECK(test::scalar_text(shard, "SELECT count(*) FROM models") == "0");
}

TEST_CASE("model fit-scan with the scan's markers: the model as the registration's prior, to 2.7 mm", "[match][cli][data]") {
  const PosedMen f;
  const auto prior = test::run_cli("model fit-scan " + f.db + " unposed --scan " + f.newcomer + "/scan/scan.ply --markers " + f.newcomer +
                                   "/scan/markers.csv -o " + (f.dir / "prior.ply").string());
  REQUIRE(prior.code == 0);
  const double error = f.error_to_truth_m(mesh::read_mesh(f.dir / "prior.ply").positions);
  INFO("the prior's fit: mean vertex error " << error * 1000 << " mm");  // 2.17 mm, measured (3.56 with the marker warp)
  CHECK(error < 0.0027);
}

TEST_CASE("model fit-markers: the markers alone place the model to its documented error", "[match][cli][data]") {
  const PosedMen f;
  const auto markers_only = test::run_cli("model fit-markers " + f.db + " unposed --markers " + f.newcomer + "/scan/markers.csv -o " +
                                          (f.dir / "markers.ply").string());
  REQUIRE(markers_only.code == 0);
  const double error = f.error_to_truth_m(mesh::read_mesh(f.dir / "markers.ply").positions);
  // docs/performance.md: marker-only fits with a model of the generator's truth, 4.0-4.2 mm on
  // bench_match's people; 3.0 mm for this newcomer against this model (measured).
  INFO("the marker-only fit: mean vertex error " << error * 1000 << " mm");
  CHECK(error < 0.0033);
}

TEST_CASE("a lab's own marker names: a landmark file, or a set stored in the database", "[match][cli][data]") {
  const PosedMen f;
  std::string lab = "name,vertex\n", renamed = "name,x,y,z\n";
  {
    const auto markers = read_file(f.newcomer + "/scan/markers.csv");
    const auto& landmarks = test::makehuman().body_template().landmarks;
    std::map<std::string, int> vertex;
    for (const auto& l : landmarks) vertex[l.name] = l.vertex;
    std::istringstream in(markers);
    std::string line;
    std::getline(in, line);
    int i = 0;
    while (std::getline(in, line)) {
      const auto comma = line.find(',');
      const std::string name = line.substr(0, comma);
      lab += "LAB" + std::to_string(i) + "," + std::to_string(vertex.at(name)) + "\n";
      renamed += "LAB" + std::to_string(i++) + line.substr(comma) + "\n";
    }
  }
  test::write_text(f.dir / "lab_landmarks.csv", lab);
  test::write_text(f.dir / "lab_markers.csv", renamed);
  const std::string fit_markers = "model fit-markers " + f.db + " unposed --markers " + (f.dir / "lab_markers.csv").string();
  const auto own = test::run_cli(fit_markers + " --landmarks " + (f.dir / "lab_landmarks.csv").string() + " -o " + (f.dir / "lab.ply").string());
  CHECK(own.code == 0);
  CHECK_THAT(own.output, Contains("116 markers"));
  const auto added = test::run_cli("db landmarks add " + f.db + " lab " + (f.dir / "lab_landmarks.csv").string());
  CHECK(added.code == 0);
  CHECK_THAT(added.output, Contains("landmark set 'lab' (116 landmarks"));
  const auto stored = test::run_cli(fit_markers + " --landmarks lab -o " + (f.dir / "lab2.ply").string());
  CHECK(stored.code == 0);
  CHECK(mesh::read_mesh(f.dir / "lab2.ply").positions == mesh::read_mesh(f.dir / "lab.ply").positions);
  // The query language takes the stored set by name too (a file of that name would come first).
  const auto in_query = test::run_cli("query " + f.db + " \"SELECT markers FROM fit_markers('unposed', 'lab_markers.csv', landmarks => 'lab')\" --format csv --base-dir " +
                                      f.dir.path().string());
  CHECK(in_query.code == 0);
  CHECK_THAT(in_query.output, Contains("116"));
  const auto no_set = test::run_cli(fit_markers + " --landmarks labs -o " + (f.dir / "lab3.ply").string());
  CHECK(no_set.code != 0);
  CHECK_THAT(no_set.output, Contains("'labs' is neither a landmark file nor a landmark set") && Contains("sets: lab"));
  const auto without = test::run_cli(fit_markers + " -o " + (f.dir / "x.ply").string());
  CHECK(without.code != 0);
  CHECK_THAT(without.output, Contains("does not know: LAB0"));
  // Options without effect are errors.
  const auto idle = test::run_cli("model fit-scan " + f.db + " unposed --scan " + f.newcomer + "/scan/scan.ply --landmarks " +
                                  (f.dir / "lab_landmarks.csv").string() + " -o " + (f.dir / "x.ply").string());
  CHECK(idle.code != 0);
  CHECK_THAT(idle.output, Contains("--landmarks names the markers of --markers"));
}

TEST_CASE("a scan with no body-sized piece, and a stored joint the rig lacks, are refused by name", "[match][cli][data]") {
  const PosedMen f;
  mesh::Mesh cube = test::unit_cube();
  cube.positions *= 0.3;
  mesh::write_mesh(cube, f.dir / "cube.ply");
  const auto small = test::run_cli("model fit-scan " + f.db + " unposed --scan " + (f.dir / "cube.ply").string() + " -o " + (f.dir / "x.ply").string());
  CHECK(small.code != 0);
  CHECK_THAT(small.output, Contains("no body-sized piece") && Contains("0.30 m tall"));
  // A stored pose that turns a joint the rig does not have: the model build names it.
  {
    store::Connection w = store::open_database(f.db, true);
    w.exec("INSERT INTO fit_joint_rotations (fit_id, joint, x, y, z) VALUES (1, 'elbow.L', 0, 0, 0)");
  }
  const auto bad_joint = test::run_cli("model build " + f.db + " broken --components 4");
  CHECK(bad_joint.code != 0);
  CHECK_THAT(bad_joint.output, Contains("fit 1") && Contains("'elbow.L'"));
}

TEST_CASE("a model of another template is refused by name", "[match]") {
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(30), variances = Eigen::VectorXd::Ones(2);
  Eigen::MatrixXd components = Eigen::MatrixXd::Zero(30, 2);
  const store::TemplateRecord t = app::makehuman_template_record(test::makehuman());
  CHECK_THROWS_WITH(match::ArticulatedBody(match::ShapeSpace{&mean, &components, &variances}, *t.rig),
                    Contains("10 vertices") && Contains("another template"));
}

TEST_CASE("an edit along an unposed model happens in the rest pose: a posed person made taller keeps the stance", "[match][data]") {
  body::MakeHuman& mh = test::makehuman();
  store::TemplateRecord t = app::makehuman_template_record(mh);
  t.id = 1;
  const mesh::Points& rest = t.rest_positions;
  // One component, taller (stature grows from the floor up), unit length as a PCA component is.
  store::StoredModel m;
  m.name = "taller";
  m.template_id = t.id;
  m.options_json = R"({"pose":"unposed"})";
  m.model.mean = body::as_row(rest).transpose();
  m.model.components = Eigen::MatrixXd::Zero(3 * rest.rows(), 1);
  const double floor = rest.col(1).minCoeff();
  for (Eigen::Index v = 0; v < rest.rows(); ++v) m.model.components(3 * v + 1, 0) = rest(v, 1) - floor;
  m.model.components.col(0).normalize();
  m.model.variances = Eigen::VectorXd::Ones(1);
  body::PopulationOptions po;
  po.seed = 47;
  po.pose_deg = 15;
  body::Person person = body::draw_person(po, 0);
  const mesh::Points posed = body::realise_person(mh, person);

  // No move: the body comes back (unposed and reposed).
  const app::ModelMove same = app::move_along_model(t, m, posed, Eigen::VectorXd::Zero(1));
  CHECK((same.positions - posed).rowwise().norm().maxCoeff() < 1e-5);
  // A move: the stance is the person's (estimated afresh on the moved body), and the weights
  // are the unposed person's moved along the component (not those of a posed body).
  const Eigen::VectorXd dp = Eigen::VectorXd::Constant(1, 3.0);  // some 4 cm taller
  const app::ModelMove taller = app::move_along_model(t, m, posed, dp);
  const body::BodyRig& rig = t.require_rig();
  body::BodyPose before = match::estimate_pose(rig, rest, t.triangles, posed);
  const body::BodyPose after = match::estimate_pose(rig, rest, t.triangles, taller.positions);
  CHECK(taller.positions.col(1).maxCoeff() - taller.positions.col(1).minCoeff() >
        posed.col(1).maxCoeff() - posed.col(1).minCoeff() + 0.03);
  // The stance is each body segment's orientation: the joints' rotations composed down the
  // chain (adjacent spine segments may share a bend differently between two estimates).
  auto orientations = [&](const body::BodyPose& p) {
    std::vector<Eigen::Matrix3d> g(p.joints.size(), Eigen::Matrix3d::Identity());
    for (size_t j = 1; j < p.joints.size(); ++j) g[j] = g[static_cast<size_t>(rig.parent[j])] * body::rotation_of(p.joints[j]);
    return g;
  };
  const std::vector<Eigen::Matrix3d> g0 = orientations(before), g1 = orientations(after);
  double turned = 0;
  for (size_t j = 1; j < g0.size(); ++j) turned = std::max(turned, Eigen::AngleAxisd(g0[j].transpose() * g1[j]).angle() * 180 / M_PI);
  INFO("largest change of a segment's orientation " << turned << " degrees");
  CHECK(turned < 1);
  CHECK(taller.weights(0) == Approx(m.model.project(match::unpose(rig, posed, before, rest))(0) + 3).margin(1e-6));
  // A body of another template is refused.
  CHECK_THROWS_WITH(app::move_along_model(t, m, posed.topRows(100), dp), Contains("not of model 'taller''s template"));
}
