// The streamed, randomized PCA against the exact Gram method, on 1,000 MakeHuman bodies.
#include <catch2/catch.hpp>

#include <Eigen/SVD>

#include "body/population.h"
#include "common/random.h"
#include "helpers.h"
#include "model/body_source.h"
#include "model/pca.h"
#include "model/randomized_pca.h"

using namespace bodyspace;

namespace {
// 1,000 people of both sexes: drawn macro parameters and the population's local modifiers,
// composed once each (the population generator's stature and BMI solve would take 40x longer
// and change nothing the PCA sees), with the codec's quantisation noise. (On bench_match's 300
// registration fits, whose spectrum is flatter, the same settings gave 1e-5 and 0.22 degrees;
// 2 power iterations gave 1.6 degrees, hence 3.)
const body::BodyMatrix& thousand_bodies() {
  static const body::BodyMatrix bodies = [] {
    body::MakeHuman& mh = test::makehuman();
    const int count = 1000, n = 13380;
    body::PopulationOptions po;
    po.seed = 1701;
    body::BodyMatrix out(count, 3 * n);
    const auto& mods = body::population_modifiers();
    for (int i = 0; i < count; ++i) {
      body::Person person = body::draw_person(po, i);
      Random r = Random::stream(po.seed, static_cast<std::uint64_t>(i));
      person.macro.height = r.uniform();
      person.macro.weight = r.uniform(0.2, 0.9);
      std::vector<body::LocalTarget> locals;
      for (size_t k = 0; k < mods.size(); ++k)
        for (const body::LocalTarget& t : mh.find_modifier(mods[k])->targets_for(person.modifier_values[k])) locals.push_back(t);
      const mesh::Points p = mh.body_positions(mh.compose(person.macro, locals).full);
      out.row(i) = body::as_row(p);
      // What the database's codec leaves on every stored body: an error of up to 0.1 mm a
      // coordinate (MakeHuman's units are decimetres), a floor under the spectrum.
      for (Eigen::Index c = 0; c < out.cols(); ++c) out(i, c) += r.uniform(-0.001, 0.001);
    }
    return out;
  }();
  return bodies;
}

// The largest principal angle, in degrees, between the spans of a's and b's first `k` columns.
double largest_angle_deg(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, int k) {
  const Eigen::MatrixXd c = a.leftCols(k).transpose() * b.leftCols(k);
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(c);
  return std::acos(std::min(1.0, svd.singularValues().minCoeff())) * 180 / M_PI;
}
}  // namespace

TEST_CASE("the randomized PCA streamed in blocks agrees with the exact Gram method on 1000 bodies", "[model][pca][data]") {
  const body::BodyMatrix& x = thousand_bodies();
  const model::MatrixBodies source(x);
  model::PcaOptions o;
  o.components = 50;
  o.method = model::PcaMethod::gram;
  const model::PcaResult exact = model::principal_components(source, o, true);
  o.method = model::PcaMethod::randomized;
  const model::PcaResult fast = model::principal_components(source, o, true);
  REQUIRE(exact.method == model::PcaMethod::gram);
  REQUIRE(fast.method == model::PcaMethod::randomized);
  REQUIRE(fast.model.component_count() == 50);
  double worst = 0;
  for (int i = 0; i < 30; ++i)
    worst = std::max(worst, std::abs(fast.model.variances(i) / exact.model.variances(i) - 1));
  INFO("largest relative difference of the leading 30 variances: " << worst);
  CHECK(worst < 0.005);
  const double angle = largest_angle_deg(exact.model.components, fast.model.components, 30);
  INFO("largest principal angle between the leading 30-dimensional subspaces: " << angle << " degrees");
  CHECK(angle < 1.0);
  // The mean and the total variance are exact (they need no iteration).
  CHECK((fast.model.mean - exact.model.mean).cwiseAbs().maxCoeff() < 1e-12);
  CHECK(fast.model.total_variance == Approx(exact.model.total_variance).epsilon(1e-9));
  // Orthonormal components, and the training weights are the bodies' projections.
  CHECK((fast.model.components.transpose() * fast.model.components - Eigen::MatrixXd::Identity(50, 50)).cwiseAbs().maxCoeff() < 1e-10);
  REQUIRE(fast.training_weights.rows() == 1000);
  REQUIRE(fast.training_weights.cols() == 50);
  for (int i : {0, 499, 999}) {
    const Eigen::VectorXd w = fast.model.components.transpose() * (x.row(i).transpose() - fast.model.mean);
    CHECK((w - fast.training_weights.row(i).transpose()).cwiseAbs().maxCoeff() < 1e-9);
  }
  // Reproducible under a seed; another seed gives another start but the same leading space.
  const model::PcaResult again = model::principal_components(source, o, false);
  CHECK(again.model.components == fast.model.components);
  CHECK(again.model.variances == fast.model.variances);
  o.seed = 2;
  const model::PcaResult other = model::principal_components(source, o, false);
  CHECK(other.model.components != fast.model.components);
  CHECK(largest_angle_deg(other.model.components, fast.model.components, 30) < 1.0);
}

TEST_CASE("the automatic choice keeps the exact method for few bodies and streams many", "[model][pca]") {
  model::PcaOptions o;
  CHECK(model::resolve_pca_method(1000, 40140, o) == model::PcaMethod::gram);
  CHECK(model::resolve_pca_method(10000, 40140, o) == model::PcaMethod::randomized);
  // Few bodies that would not fit the memory the exact method may take stream too.
  CHECK(model::resolve_pca_method(1500, 1000000, o) == model::PcaMethod::randomized);
  o.method = model::PcaMethod::gram;
  CHECK(model::resolve_pca_method(100000, 40140, o) == model::PcaMethod::gram);
  CHECK(model::parse_pca_method("exact") == model::PcaMethod::gram);
  CHECK_THROWS_WITH(model::parse_pca_method("svd"), Catch::Contains("gram (exact), randomized or automatic"));
}

TEST_CASE("the randomized PCA refuses what it cannot do, naming the body", "[model][pca]") {
  body::BodyMatrix x = body::BodyMatrix::Random(20, 30);
  model::PcaOptions o;
  o.method = model::PcaMethod::randomized;
  o.components = 20;
  const model::MatrixBodies source(x);
  CHECK_THROWS_WITH(model::principal_components(source, o, false), Catch::Contains("1 to 19"));
  o.components = 5;
  x(13, 7) = std::nan("");
  CHECK_THROWS_WITH(model::principal_components(source, o, false), Catch::Contains("body 14 of 20"));
  x(13, 7) = 0;
  // By a variance share: the fewest components that keep it.
  o.components = 0;
  o.variance_fraction = 0.9;
  const model::PcaResult r = model::principal_components(source, o, true);
  CHECK(r.model.variances.sum() >= 0.9 * r.model.total_variance);
  CHECK(r.model.variances.head(r.model.component_count() - 1).sum() < 0.9 * r.model.total_variance);
  CHECK(r.training_weights.cols() == r.model.component_count());
}
