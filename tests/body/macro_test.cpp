#include <catch2/catch.hpp>

#include <map>

#include "body/macro.h"
#include "common/errors.h"
#include "helpers.h"

using namespace bodyspace;
using Catch::Matchers::Contains;

TEST_CASE("macro factors follow MakeHuman's piecewise-linear rules", "[body][macro]") {
  body::MacroParameters p;
  p.gender = 0.3;
  p.age = 0.75;
  p.muscle = 0.8;
  p.weight = 0.2;
  p.height = 0.9;
  p.proportions = 0.25;
  p.african = 0.2;
  p.asian = 0.3;
  p.caucasian = 0.5;
  auto f = body::macro_factors(p);
  CHECK(f["male"] == Approx(0.3));
  CHECK(f["female"] == Approx(0.7));
  CHECK(f["old"] == Approx(0.5));
  CHECK(f["young"] == Approx(0.5));
  CHECK(f["child"] == 0.0);
  CHECK(f["baby"] == 0.0);
  CHECK(f["maxmuscle"] == Approx(0.6));
  CHECK(f["averagemuscle"] == Approx(0.4));
  CHECK(f["minmuscle"] == 0.0);
  CHECK(f["minweight"] == Approx(0.6));
  CHECK(f["averageweight"] == Approx(0.4));
  CHECK(f["maxheight"] == Approx(0.8));
  CHECK(f["minheight"] == 0.0);
  CHECK(f["uncommonproportions"] == Approx(0.5));
  CHECK(f["idealproportions"] == 0.0);
  CHECK(f["asian"] == Approx(0.3));

  p.age = 0.1;  // a child of 5.8 years
  f = body::macro_factors(p);
  CHECK(f["baby"] == Approx(1 - 0.5333));
  CHECK(f["young"] == 0.0);
  CHECK(f["child"] == Approx(0.5333));
  CHECK(f["old"] == 0.0);
  p.age = 0.3;
  f = body::macro_factors(p);
  CHECK(f["young"] == Approx(3.2 * 0.1125));
  CHECK(f["child"] == Approx(1 - 3.2 * 0.1125));
}

TEST_CASE("a macro target's weight is the product of its name's factors", "[body][macro]") {
  body::MacroParameters p;
  p.gender = 0.8;
  p.age = 0.6;
  p.muscle = 0.9;
  p.weight = 0.5;
  const auto f = body::macro_factors(p);
  CHECK(body::macro_target_weight("universal-male-young-maxmuscle-averageweight", f) == Approx(0.8 * 0.8 * 0.8 * 1.0));
  CHECK(body::macro_target_weight("asian-female-old", f) == Approx(1.0 / 3 * 0.2 * 0.2));
  CHECK(body::macro_target_weight("male-young-maxmuscle-averageweight-maxheight", f) == 0.0);
  CHECK_THROWS_WITH(body::macro_target_weight("universal-male-teen", f), Contains("'teen'"));
}

TEST_CASE("age parameter and years map both ways", "[body][macro]") {
  CHECK(body::age_years_from_parameter(0.0) == 1.0);
  CHECK(body::age_years_from_parameter(0.1875) == Approx(10.0));
  CHECK(body::age_years_from_parameter(0.5) == Approx(25.0));
  CHECK(body::age_years_from_parameter(1.0) == Approx(90.0));
  for (double y : {1.0, 10.0, 18.0, 25.0, 40.0, 90.0})
    CHECK(body::age_years_from_parameter(body::age_parameter_from_years(y)) == Approx(y));
  CHECK_THROWS_AS(body::age_parameter_from_years(95), Error);
}

TEST_CASE("macro parameters are validated by name", "[body][macro][errors]") {
  body::MacroParameters p;
  p.muscle = 1.5;
  CHECK_THROWS_WITH(p.validate(), Contains("'muscle'"));
  p.muscle = 0.5;
  p.asian = 0.9;
  CHECK_THROWS_WITH(p.validate(), Contains("sum to 1"));
}

TEST_CASE("on the real data, each macro group's weights sum to one", "[body][macro][data]") {
  // universal-*, {race}-*, height and proportions are each a partition of unity over their
  // categories (except where a factor, like min/maxheight, has no 'average' file).
  const auto& model = test::makehuman();
  const auto files = body::list_macro_targets((model.location().path / "targets").string());
  CHECK(files.size() == 348);
  body::MacroParameters p;
  p.gender = 0.35;
  p.age = 0.62;
  p.muscle = 0.7;
  p.weight = 0.3;
  p.height = 0.5;  // minheight = maxheight = 0: the height group is silent
  p.proportions = 0.8;
  p.african = 0.1;
  p.asian = 0.6;
  p.caucasian = 0.3;
  std::map<std::string, double> sum;
  for (const auto& wt : body::weigh_macro_targets(files, p)) {
    const std::string group = wt.path.find("/height/") != std::string::npos        ? "height"
                              : wt.path.find("/proportions/") != std::string::npos ? "proportions"
                              : wt.path.find("universal") != std::string::npos     ? "universal"
                                                                                   : "race";
    sum[group] += wt.weight;
  }
  CHECK(sum["universal"] == Approx(1.0));
  CHECK(sum["race"] == Approx(1.0));
  CHECK(sum.count("height") == 0);
  CHECK(sum["proportions"] == Approx(0.6));  // idealproportions = 2p - 1
}
