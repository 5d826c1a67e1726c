// ISO 20685-1's judgement of a measuring method: Student's t quantiles, the 95 % interval of a
// mean difference, the allowance of each class, and the class of every measurement of the set.
#include <catch2/catch.hpp>

#include <map>

#include "anthropometry/definitions.h"
#include "anthropometry/iso_20685.h"
#include "common/errors.h"

using namespace bodyspace;
using namespace bodyspace::anthropometry;

TEST_CASE("t(0.975) matches the tables, and tends to the normal's 1.96", "[anthropometry][iso]") {
  CHECK(t_975(1) == Approx(12.706).margin(0.001));
  CHECK(t_975(2) == Approx(4.303).margin(0.001));
  CHECK(t_975(9) == Approx(2.262).margin(0.001));
  CHECK(t_975(29) == Approx(2.045).margin(0.001));
  CHECK(t_975(100000) == Approx(1.960).margin(0.001));
}

TEST_CASE("an agreement's interval is t sd / sqrt(n) about the mean difference, and judged against the allowance", "[anthropometry][iso]") {
  // Differences 1..5 mm: mean 3, sd sqrt(2.5), half-interval 2.776 * 1.581 / sqrt(5) = 1.963 mm.
  const Agreement a = agreement({0.001, 0.002, 0.003, 0.004, 0.005});
  CHECK(a.people == 5);
  CHECK(a.mean_m == Approx(0.003));
  CHECK(a.sd_m == Approx(0.0015811).epsilon(1e-4));
  CHECK(a.ci95_half_m == Approx(0.0019632).epsilon(1e-3));
  CHECK(a.mean_abs_m == Approx(0.003));
  CHECK(a.within(0.005));     // 3 + 1.96 = 4.96 mm
  CHECK_FALSE(a.within(0.0049));
  // A bias of either sign is judged the same way.
  CHECK(agreement({-0.001, -0.002, -0.003, -0.004, -0.005}).within(0.005));
  CHECK_FALSE(agreement({-0.001, -0.002, -0.003, -0.004, -0.005}).within(0.0049));
  CHECK_THROWS_WITH(agreement({0.001}), Catch::Contains("at least 2 people"));
  CHECK_THROWS_WITH(agreement({0.001, std::nan("")}), Catch::Contains("not a number"));
}

TEST_CASE("every measurement of the set has its ISO 20685-1 class and allowance", "[anthropometry][iso]") {
  std::map<IsoClass, int> count;
  for (const auto& d : default_definitions()) ++count[iso_class(d)];
  CHECK(count[IsoClass::height] == 7);
  CHECK(count[IsoClass::large_girth] == 6);  // chest, underbust, waist, high hip, hip, thigh
  CHECK(count[IsoClass::small_girth] == 7);  // neck, knee, calf, ankle, upper arm, elbow, wrist
  CHECK(count[IsoClass::head] == 1);
  CHECK(count[IsoClass::breadth] == 2);  // shoulders, across the back
  CHECK(count[IsoClass::length] == 3);   // arm, back, crotch
  CHECK(iso_class(find_definition(default_definitions(), "waist")) == IsoClass::large_girth);
  CHECK(iso_allowance_m(IsoClass::large_girth) == 0.009);
  CHECK(iso_allowance_m(IsoClass::height) == 0.004);
  CHECK(iso_allowance_m(IsoClass::length) == 0.005);
  CHECK(iso_allowance_m(IsoClass::head) == 0.002);
}
