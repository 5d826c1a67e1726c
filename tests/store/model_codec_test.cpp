#include <catch2/catch.hpp>

#include "common/errors.h"
#include "store/model_codec.h"

using namespace bodyspace;
using Catch::Matchers::Contains;

namespace {
body::ShapeModel tiny() {
  body::ShapeModel m;
  m.mean = Eigen::VectorXd::LinSpaced(6, -1.5, 2.5);
  m.components = Eigen::MatrixXd::Random(6, 2);
  m.variances = Eigen::Vector2d(0.25, 1e-3);
  m.total_variance = 0.3;
  m.training_count = 7;
  return m;
}
}  // namespace

TEST_CASE("a stored shape model reads back the same (components as float)", "[store][model]") {
  const body::ShapeModel m = tiny();
  const body::ShapeModel back = store::decode_model(store::encode_model(m), "test");
  CHECK(back.mean == m.mean);
  CHECK(back.variances == m.variances);
  CHECK(back.total_variance == m.total_variance);
  CHECK(back.training_count == 7);
  CHECK((back.components - m.components).cwiseAbs().maxCoeff() < 1e-6);
}

TEST_CASE("a stored shape model's bytes are little-endian whatever the host", "[store][model]") {
  const std::string bytes = store::encode_model(tiny());
  REQUIRE(bytes.size() == 4 + 12 + 8 + 6 * 8 + 2 * 8 + 12 * 4);
  CHECK(bytes.substr(0, 4) == "BSM1");
  // d = 6, k = 2, training count 7: least significant byte first.
  CHECK(bytes.substr(4, 12) == std::string("\x06\0\0\0\x02\0\0\0\x07\0\0\0", 12));
  // total variance 0.3 = 0x3FD3333333333333, low byte first.
  CHECK(bytes.substr(16, 8) == std::string("\x33\x33\x33\x33\x33\x33\xd3\x3f", 8));
}

TEST_CASE("a stored shape model that is cut short or is not one is refused by name", "[store][model][errors]") {
  const std::string bytes = store::encode_model(tiny());
  CHECK_THROWS_WITH(store::decode_model(bytes.substr(0, 30), "model 'x'"), Contains("model 'x'") && Contains("does not match"));
  CHECK_THROWS_WITH(store::decode_model(bytes.substr(0, 10), "model 'x'"), Contains("truncated"));
  CHECK_THROWS_WITH(store::decode_model("PK\3\4 not a model", "model 'x'"), Contains("not a bodyspace shape model"));
}
