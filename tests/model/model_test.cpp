#include <catch2/catch.hpp>

#include <cmath>

#include <Eigen/SVD>

#include "body/measurements.h"
#include "body/population.h"
#include "common/errors.h"
#include "match/body_rig.h"
#include "match/scan_search.h"
#include "transfer/joint_regressor.h"
#include "helpers.h"
#include "model/body_source.h"
#include "model/evaluation.h"
#include "model/features.h"
#include "model/shape_model.h"
#include "model/synthesis.h"

using namespace bodyspace;

namespace {
struct Population {
  body::BodyMatrix bodies;
  Eigen::MatrixXd features;  // height, cbrt(weight)
  std::vector<mesh::Points> positions;
};

Population population(int count, std::uint64_t seed) {
  body::PopulationOptions po;
  po.seed = seed;
  po.sex = body::SexChoice::female;
  Population p;
  p.bodies.resize(count, 3 * 13380);
  p.features.resize(count, 2);
  for (int i = 0; i < count; ++i) {
    body::Person person = body::draw_person(po, i);
    const mesh::Points b = body::realise_person(test::makehuman(), person);
    p.bodies.row(i) = body::as_row(b);
    p.features(i, 0) = person.measured.stature_m;
    p.features(i, 1) = std::cbrt(person.measured.mosteller_weight_kg);
    p.positions.push_back(b);
  }
  return p;
}

const Population& shared_population() {
  static const Population p = population(60, 21);
  return p;
}
}  // namespace

TEST_CASE("PCA through the Gram matrix matches a dense SVD of the same data", "[model][pca][data]") {
  const Population& p = shared_population();
  model::PcaOptions o;
  o.components = 10;
  const body::ShapeModel m = model::build_model(p.bodies, o);
  Eigen::MatrixXd xc = p.bodies;
  xc.rowwise() -= xc.colwise().mean();
  const Eigen::BDCSVD<Eigen::MatrixXd> svd(xc, Eigen::ComputeThinV);
  for (int i = 0; i < 10; ++i) {
    const double expected = svd.singularValues()(i) * svd.singularValues()(i) / static_cast<double>(p.bodies.rows() - 1);
    CHECK(std::abs(m.variances(i) - expected) <= 1e-6 * expected);
    // The same direction up to sign.
    CHECK(std::abs(m.components.col(i).dot(svd.matrixV().col(i))) == Approx(1).epsilon(1e-6));
  }
  CHECK((m.components.transpose() * m.components - Eigen::MatrixXd::Identity(10, 10)).cwiseAbs().maxCoeff() < 1e-9);
  // Projection and reconstruction: a training body is rebuilt within what the dropped components hold.
  const Eigen::VectorXd w = m.project(p.positions[0]);
  CHECK(w.size() == 10);
  CHECK((m.body(w) - p.positions[0]).rowwise().norm().mean() < 0.01);
  // Chosen by variance: the fewest components that keep 99 %.
  model::PcaOptions f;
  f.variance_fraction = 0.99;
  const body::ShapeModel by_fraction = model::build_model(p.bodies, f);
  CHECK(by_fraction.variances.sum() >= 0.99 * by_fraction.total_variance);
  CHECK(by_fraction.variances.head(by_fraction.component_count() - 1).sum() < 0.99 * by_fraction.total_variance);
}

TEST_CASE("models refuse too few bodies and too many components", "[model][pca][data]") {
  const Population& p = shared_population();
  CHECK_THROWS_WITH(model::build_model(p.bodies.topRows(1)), Catch::Contains("at least 2 bodies"));
  model::PcaOptions o;
  o.components = 60;
  CHECK_THROWS_WITH(model::build_model(p.bodies, o), Catch::Contains("at most 59"));
  body::BodyMatrix same(3, 9);
  same.setOnes();
  o.components = 1;
  CHECK_THROWS_WITH(model::build_model(same, o), Catch::Contains("span only 0"));
}

TEST_CASE("synthesis is seeded, and truncation bounds the weights", "[model][synthesis][data]") {
  model::PcaOptions o;
  o.components = 8;
  const body::ShapeModel m = model::build_model(shared_population().bodies, o);
  model::SynthesisOptions s;
  s.count = 200;
  s.seed = 3;
  s.truncate_sigma = 2;
  const Eigen::MatrixXd w = model::sample_weights(m, s), again = model::sample_weights(m, s);
  CHECK(w == again);
  for (int j = 0; j < 8; ++j) CHECK(w.col(j).cwiseAbs().maxCoeff() <= 2 * std::sqrt(m.variances(j)) + 1e-12);
  const body::BodyMatrix b = model::synthesize(m, w.topRows(3));
  CHECK((body::as_body(b.row(1).transpose()) - m.body(w.row(1).transpose())).cwiseAbs().maxCoeff() < 1e-12);
  const mesh::Points half = model::morph(shared_population().positions[0], shared_population().positions[1], 0.5);
  CHECK((half - 0.5 * (shared_population().positions[0] + shared_population().positions[1])).cwiseAbs().maxCoeff() < 1e-15);
}

TEST_CASE("the feature map makes people of the height asked for, and edits them by it", "[model][features][data]") {
  const Population& p = shared_population();
  model::PcaOptions o;
  o.components = 20;
  const body::ShapeModel m = model::build_model(p.bodies, o);
  Eigen::MatrixXd w(p.bodies.rows(), 20);
  for (Eigen::Index i = 0; i < w.rows(); ++i) w.row(i) = m.project(p.positions[static_cast<size_t>(i)]).transpose();
  const body::FeatureMap f = model::fit_feature_map(w, p.features, {"height", "weight"});
  CHECK(f.r2(0) > 0.95);
  const auto& tris = test::makehuman().body_template().mesh.triangles;
  double err = 0;
  int count = 0;
  for (double h : {1.55, 1.65, 1.75}) {
    Eigen::Vector2d feat(h, std::cbrt(22.0 * h * h));
    const double stature = body::measure(m.body(model::weights_for(f, feat)), tris).stature_m;
    err += std::abs(stature - h);
    ++count;
  }
  CHECK(err / count < 0.015);
  // +5 cm on a training body.
  const Eigen::VectorXd dp = model::delta_weights(f, Eigen::Vector2d(0.05, 0));
  const mesh::Points taller = p.positions[3] + body::as_body(m.components * dp);
  const double d = body::measure(taller, tris).stature_m - body::measure(p.positions[3], tris).stature_m;
  CHECK(d == Approx(0.05).margin(0.01));
  Eigen::MatrixXd constant = p.features;
  constant.col(1).setConstant(4);
  CHECK_THROWS_WITH(model::fit_feature_map(w, constant, {"height", "weight"}), Catch::Contains("'weight' is the same for every body"));
}

TEST_CASE("the Gram-matrix evaluation agrees with explicit leave-one-out models", "[model][evaluation][data]") {
  const Population& p = shared_population();
  const body::BodyMatrix few = p.bodies.topRows(8);
  model::EvaluationOptions o;
  o.max_components = 3;
  o.samples = 50;
  const model::Evaluation e = model::evaluate_model(few, o);
  REQUIRE(e.k.size() == 3);
  // Brute force for k = 2: build on 7, reconstruct the 8th, RMS per-vertex error.
  double sum = 0;
  for (int i = 0; i < 8; ++i) {
    body::BodyMatrix rest(7, few.cols());
    for (int j = 0, r = 0; j < 8; ++j)
      if (j != i) rest.row(r++) = few.row(j);
    model::PcaOptions po;
    po.components = 2;
    const body::ShapeModel m = model::build_model(rest, po);
    const mesh::Points x = body::as_body(few.row(i).transpose());
    const mesh::Points rec = m.body(m.project(x));
    sum += 1000 * std::sqrt((rec - x).squaredNorm() / 13380.0);
  }
  CHECK(e.generalisation_mm[1] == Approx(sum / 8).epsilon(1e-6));
  for (size_t k = 1; k < 3; ++k) {
    CHECK(e.compactness[k] >= e.compactness[k - 1]);
    CHECK(e.generalisation_mm[k] <= e.generalisation_mm[k - 1] + 1e-9);
  }
  CHECK(e.compactness.back() <= 1.0);
  CHECK_THROWS_AS(model::evaluate_model(few.topRows(2), o), Error);
  // Streamed from blocks of 3 bodies (blocks that do not divide the 8): the same Gram matrix,
  // so the same figures.
  const model::MatrixBodies source(few);
  Eigen::VectorXd mean;
  const Eigen::MatrixXd exact = model::centred_gram(few, mean), streamed = model::centred_gram(source, 3);
  CHECK((streamed - exact).cwiseAbs().maxCoeff() <= 1e-9 * exact.cwiseAbs().maxCoeff());
  const model::Evaluation s = model::evaluate_model(source, o);
  for (size_t k = 0; k < 3; ++k) {
    CHECK(s.compactness[k] == Approx(e.compactness[k]).epsilon(1e-9));
    CHECK(s.generalisation_mm[k] == Approx(e.generalisation_mm[k]).epsilon(1e-9));
    CHECK(s.specificity_mm[k] == Approx(e.specificity_mm[k]).epsilon(1e-6));
  }
}

TEST_CASE("a marker-only fit of the articulated model beats the mean body by far", "[model][fit][data]") {
  const Population& p = shared_population();
  model::PcaOptions o;
  o.components = 30;
  const body::ShapeModel m = model::build_model(p.bodies.topRows(50), o);
  const auto& t = test::makehuman().body_template();
  const match::ShapeSpace space{&m.mean, &m.components, &m.variances};
  const body::BodyRig rig = match::make_rig(test::makehuman().skeleton(), test::makehuman().skin_weights(),
                                             transfer::default_joint_regressor(), t.vertex_count());
  const match::ArticulatedBody body(space, rig);
  double fit_err = 0, mean_err = 0;
  const mesh::Points mean_body = m.body(Eigen::VectorXd::Zero(0));
  for (int i = 50; i < 60; ++i) {
    const mesh::Points& truth = p.positions[static_cast<size_t>(i)];
    std::vector<int> ids;
    std::vector<Eigen::Vector3d> pos;
    for (const auto& l : t.landmarks) {
      ids.push_back(l.vertex);
      pos.push_back(truth.row(l.vertex).transpose());
    }
    const match::BodyMatch r = match::match_markers(body, {ids, pos}, {});
    fit_err += (r.positions - truth).rowwise().norm().mean();
    mean_err += (mean_body - truth).rowwise().norm().mean();
  }
  CHECK(fit_err < 0.5 * mean_err);
  CHECK_THROWS_WITH(match::match_markers(body, {{1, 2}, {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()}}, {}),
                    Catch::Contains("at least 3 markers"));
  // A sigma of 0, NaN or 1e-300 overflowed the solver's residuals (Ceres gave up, the fit was
  // kept): refused, as negative and absurdly large ones are.
  for (double sigma : {0.0, std::nan(""), 1e-300, -0.005, 5.0}) {
    match::MatchOptions bad;
    bad.marker_sigma_m = sigma;
    CHECK_THROWS_WITH(match::match_markers(body, {{1, 2, 3}, {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()}}, bad),
                      Catch::Contains("the markers' noise (sigma) must be between 0.1 and 1000 mm"));
  }
}
