// bodyspace query as a user runs it: a statement argument, a script file, standard input,
// output formats, exit codes, and the files it refuses.
#include <catch2/catch.hpp>

#include "common/file_util.h"
#include "helpers.h"
#include "query_fixture.h"

using namespace bodyspace;
using Catch::Matchers::Contains;

TEST_CASE("bodyspace query: argument, file and stdin, formats, errors exit non-zero", "[query][cli]") {
  test::QueryFixture fixture(false);
  const std::string db = fixture.database().string();
  const auto one = test::run_cli("query " + db + " \"SELECT sex, count(*) AS n FROM bodies GROUP BY sex ORDER BY sex\"");
  CHECK(one.code == 0);
  CHECK(one.output == "sex,n\nF,7\nM,13\n");  // CSV when not on a terminal
  const auto json = test::run_cli("query " + db + " --format json \"SELECT count(*) AS n FROM bodies\"");
  CHECK(json.output == "[\n{\"n\":20}\n]\n");
  const auto two = test::run_cli("query " + db + " \"SELECT 1; SELECT 2\"");
  CHECK(two.code != 0);
  CHECK_THAT(two.output, Contains("only one statement in an argument"));

  test::write_text(fixture.dir() / "script.sql",
                   "-- a model, then people made from it\n"
                   "CREATE MODEL m OPTIONS (components = 4) AS SELECT * FROM bodies;\n"
                   ".mode csv\n"
                   "SELECT count(*) AS n FROM synthesize('m', 25, 3);\n");
  const auto file = test::run_cli("query " + db + " --file " + (fixture.dir() / "script.sql").string());
  CHECK(file.code == 0);
  CHECK_THAT(file.output, Contains("m,20,4,") && Contains("n\n25\n"));
  const auto piped = test::run_cli("query " + db + " < " + (fixture.dir() / "script.sql").string());
  CHECK(piped.code != 0);  // the model exists now: the script stops at its first statement
  CHECK_THAT(piped.output, Contains("<stdin>:2:14: a model named 'm' exists"));

  // .output sends results to a file, and back.
  test::write_text(fixture.dir() / "to-file.sql", ".output " + (fixture.dir() / "result.csv").string() +
                                                      "\nSELECT count(*) AS n FROM bodies;\n.output\nSELECT 'back' AS here;\n");
  const auto redirected = test::run_cli("query " + db + " --file " + (fixture.dir() / "to-file.sql").string());
  CHECK(redirected.output == "here\nback\n");
  CHECK(read_file(fixture.dir() / "result.csv") == "n\n20\n");

  const auto bad = test::run_cli("query " + db + " \"SELECT * FROM nowhere\"");
  CHECK(bad.code == 1);
  CHECK_THAT(bad.output, Contains("bodyspace: error: <argument>:1:15: no such table: nowhere"));
  const auto missing = test::run_cli("query " + (fixture.dir() / "absent.bodydb").string() + " \"SELECT 1\"");
  CHECK(missing.code != 0);
  CHECK_THAT(missing.output, Contains("absent.bodydb"));
  test::write_text(fixture.dir() / "not-a-db.bodydb", "hello");
  const auto foreign = test::run_cli("query " + (fixture.dir() / "not-a-db.bodydb").string() + " \"SELECT 1\"");
  CHECK(foreign.code != 0);
  CHECK_THAT(foreign.output, Contains("not-a-db.bodydb"));
}
