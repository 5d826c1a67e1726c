#include <catch2/catch.hpp>

#include "helpers.h"
#include "store/catalogue.h"
#include "store/database.h"
#include "store/poses.h"

using namespace bodyspace;

TEST_CASE("a block's stored poses read at once equal each read alone, and a fit without one has none", "[store][pose][data]") {
  test::TempDir dir;
  std::string manifest = "subject,sex,age_years,height_m,weight_kg,fitted\n";
  for (int i = 0; i < 3; ++i) {
    test::write_drawn_body(dir.path(), "p" + std::to_string(i), 70 + static_cast<std::uint64_t>(i));
    manifest += "p" + std::to_string(i) + ",M,40,1.8,80,bodies/p" + std::to_string(i) + ".ply\n";
  }
  test::write_text(dir / "m.csv", manifest);
  const std::string db = (dir / "d.bodydb").string();
  REQUIRE(test::run_cli("-q import " + db + " --create --manifest " + (dir / "m.csv").string()).code == 0);
  store::Connection c = store::open_database(db, true);
  c.exec("DELETE FROM fit_poses WHERE fit_id = 2");
  const store::TemplateRecord t = store::load_template(c, 1);
  const body::BodyRig& rig = t.require_rig();
  const std::vector<std::int64_t> ids = {3, 2, 1};
  const auto block = store::load_fit_poses(c, ids.data(), ids.size(), rig);
  REQUIRE(block.size() == 3);
  CHECK(!block[1]);
  for (const size_t k : {size_t{0}, size_t{2}}) {
    const auto alone = store::load_fit_pose(c, ids[k], rig);
    REQUIRE(alone);
    REQUIRE(block[k]);
    CHECK(block[k]->rotation == alone->rotation);
    CHECK(block[k]->translation == alone->translation);
    CHECK(block[k]->residual_m == alone->residual_m);
    REQUIRE(block[k]->joints.size() == alone->joints.size());
    for (size_t j = 0; j < alone->joints.size(); ++j) CHECK(block[k]->joints[j] == alone->joints[j]);
  }
  // The fits' own poses differ (they are different people), so the block did not mix them up.
  CHECK(block[0]->translation != block[2]->translation);
}
