// The session's bodies table (query/bodies_table.h): the rows of the database's bodies view
// for any condition, whether SQLite hands the condition to the table or keeps it, and the
// same bodies whether fits are decoded ahead on other threads or not. And DecodeAhead itself.
#include <catch2/catch.hpp>

#include <thread>

#include "body/population.h"
#include "helpers.h"
#include "query/decode_ahead.h"
#include "query_fixture.h"
#include "store/body_codec.h"

using namespace bodyspace;
using Catch::Matchers::Contains;

namespace {
std::string csv(query::Session& session, const std::string& sql) {
  const test::QueryOutput out = test::run_query_script(session, sql + ";\n", query::OutputFormat::csv);
  INFO(sql << "\n" << out.text);
  CHECK_FALSE(out.failed);
  return out.text;
}
}  // namespace

TEST_CASE("bodies gives the bodies view's rows for any condition, handed to it or checked by SQLite", "[query][bodies]") {
  test::QueryFixture fixture(false);
  query::SessionOptions options;
  options.decode_threads = 1;
  query::Session session(fixture.database(), options);
  const std::string some_subject = csv(session, "SELECT subject FROM main.bodies WHERE subject_id = 4").substr(8);
  std::string upper = some_subject.substr(0, some_subject.size() - 1);
  for (char& ch : upper) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  const std::vector<std::string> conditions = {
      "1",
      "sex = 'F'",
      "stature_m > 1.7",
      "subject_id = 3",
      "subject_id IN (2, 5, 9)",
      "height_m BETWEEN 1.6 AND 1.8 AND sex <> 'F'",
      "ethnicity IS NULL",
      "ethnicity IS NOT NULL",
      "subject = '" + upper + "' COLLATE NOCASE",  // another collation: kept by SQLite
      "lower(sex) = 'f'",                         // an expression: kept by SQLite
      "stature_m > '1.7'",                        // text against a REAL column: the same affinity
      "age_years >= 30 OR weight_kg < 60",
  };
  for (const auto& c : conditions) {
    INFO(c);
    const std::string view = csv(session, "SELECT subject_id, sex, height_m, round(stature_m, 6) AS s FROM main.bodies WHERE " + c + " ORDER BY subject_id");
    CHECK(csv(session, "SELECT subject_id, sex, height_m, round(stature_m, 6) AS s FROM bodies WHERE " + c + " ORDER BY subject_id") == view);
    // With the mesh read (fits decoded ahead): the body's own stature is the stored one.
    CHECK(csv(session, "SELECT subject_id, sex, height_m, round(stature(mesh), 6) AS s FROM bodies WHERE " + c + " ORDER BY subject_id") == view);
  }
  CHECK(csv(session, "SELECT count(*) FROM bodies WHERE subject = '" + upper + "' COLLATE NOCASE") == "count(*)\n1\n");
  // Joins: with itself, and probed per row of another table.
  CHECK(csv(session, "SELECT count(*) FROM bodies a JOIN bodies b ON a.subject_id = b.subject_id") == "count(*)\n20\n");
  CHECK(csv(session, "SELECT count(*) FROM subjects s JOIN bodies b ON b.subject_id = s.id WHERE stature(b.mesh) > 1") == "count(*)\n20\n");
  // A statement that stops early (LIMIT) and the next one that reads all: nothing is left over.
  CHECK(csv(session, "SELECT count(*) FROM (SELECT stature(mesh) FROM bodies LIMIT 3)") == "count(*)\n3\n");
  CHECK(csv(session, "SELECT count(DISTINCT round(volume(mesh), 9)) AS n FROM bodies") == "n\n20\n");
  // EXPLAIN shows what the table runs over main.bodies, and SQLite's plan of that.
  CHECK_THAT(csv(session, "EXPLAIN SELECT stature(mesh) FROM bodies WHERE subject_id = 3"),
             Contains("bodies reads (and decodes fits ahead): SELECT \"\"subject_id\"\", subject_id, template_id, (SELECT positions FROM main.fits WHERE id = fit_id) FROM main.bodies WHERE \"\"subject_id\"\" = ?1") &&
                 Contains("SEARCH s USING INTEGER PRIMARY KEY (rowid=?)"));
}

TEST_CASE("bodies decoded ahead on other threads are the bodies decoded in the query's thread", "[query][bodies]") {
  test::QueryFixture fixture(false);
  const std::string sql = "SELECT subject_id, stature(mesh), volume(mesh), circumference(mesh, 'waist') FROM bodies ORDER BY subject_id DESC";
  std::string expected;
  for (int threads : {0, 1, 3}) {
    query::SessionOptions options;
    options.decode_threads = threads;
    query::Session session(fixture.database(), options);
    const std::string got = csv(session, sql);
    if (threads == 0) expected = got;
    CHECK(got == expected);
  }
}

TEST_CASE("DecodeAhead: what is taken is what decoding gives, and what is withdrawn is gone", "[query][bodies]") {
  const auto& t = test::makehuman().body_template();
  const store::BodyCodec codec(t.mesh.positions, t.mesh.triangles);
  std::vector<std::shared_ptr<const std::string>> payloads;
  body::PopulationOptions po;
  po.seed = 9;
  for (int i = 0; i < 6; ++i) {
    body::Person p = body::draw_person(po, i);
    payloads.push_back(std::make_shared<const std::string>(codec.encode(body::realise_person(test::makehuman(), p)).bytes));
  }
  query::DecodeAhead ahead(2);
  for (std::size_t i = 0; i < payloads.size(); ++i) ahead.submit(1, "body " + std::to_string(i), codec, payloads[i]);
  ahead.submit(1, "body 0", codec, payloads[0]);  // already queued: not twice
  CHECK(ahead.queued() == payloads.size());
  for (std::size_t i : {3u, 0u, 5u}) {
    mesh::Points got;
    REQUIRE(ahead.take("body " + std::to_string(i), got));
    CHECK(got == codec.decode(*payloads[i], "check"));
  }
  mesh::Points none;
  CHECK_FALSE(ahead.take("body 0", none));  // taken once
  const std::string key = "body 1";
  ahead.withdraw(1, &key);
  CHECK_FALSE(ahead.take("body 1", none));
  CHECK(ahead.queued() == 2);
  ahead.withdraw(2);  // another owner's: nothing
  CHECK(ahead.queued() == 2);
  ahead.withdraw(1);
  CHECK(ahead.queued() == 0);
  // A damaged body is not an error here: take says no, and the caller's own decoding names it.
  auto damaged = std::make_shared<const std::string>(payloads[2]->substr(0, payloads[2]->size() / 2));
  ahead.submit(1, "damaged", codec, damaged);
  CHECK_FALSE(ahead.take("damaged", none));
  CHECK(ahead.queued() == 0);
  // No workers: nothing is queued, and everything is decoded where it is asked for.
  query::DecodeAhead none_ahead(0);
  none_ahead.submit(1, "body 0", codec, payloads[0]);
  CHECK(none_ahead.queued() == 0);
}
