// The query guide cannot drift from the program: every ```sql block of docs/queries.md
// that is followed by a ```text block is run, in order, on the guide's database (the query
// fixture), and must print exactly that text (table mode, as piped in on standard input).
// With BODYSPACE_UPDATE_GUIDE=1 the test writes what each example printed into the guide
// instead (after a change that moves the figures on purpose); read the diff before committing.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <regex>

#include "common/file_util.h"
#include "query_fixture.h"

using namespace bodyspace;

TEST_CASE("query guide: every worked example in docs/queries.md prints what the guide shows", "[query][docs]") {
  const std::string guide = read_file(std::filesystem::path(BODYSPACE_SOURCE_DIR) / "docs" / "queries.md");
  const std::regex example("```sql\n([\\s\\S]*?)```\n```text\n([\\s\\S]*?)```\n");
  test::QueryFixture fixture(true);
  query::SessionOptions options;
  options.base_dir = fixture.dir();
  query::Session session(fixture.database(), options);
  int examples = 0;
  const bool update = std::getenv("BODYSPACE_UPDATE_GUIDE") != nullptr;
  std::string updated;
  std::size_t copied = 0;
  for (auto it = std::sregex_iterator(guide.begin(), guide.end(), example); it != std::sregex_iterator(); ++it) {
    const std::string sql = (*it)[1], expected = (*it)[2];
    INFO("docs/queries.md example " << examples + 1 << ":\n" << sql);
    const auto got = test::run_query_script(session, sql, query::OutputFormat::table, "<stdin>");
    if (update) {
      const auto text_at = static_cast<std::size_t>(it->position(2));
      updated += guide.substr(copied, text_at - copied) + got.text;
      copied = text_at + expected.size();
    } else {
      CHECK(got.text == expected);
    }
    ++examples;
  }
  if (update) write_file_atomic(std::filesystem::path(BODYSPACE_SOURCE_DIR) / "docs" / "queries.md", updated + guide.substr(copied));
  // The issue asks for at least ten worked examples; the guide has more.
  CHECK(examples >= 11);
  // EXPORT examples wrote their files.
  CHECK(std::filesystem::exists(fixture.dir() / "averages" / "F.ply"));
  CHECK(std::filesystem::exists(fixture.dir() / "women" / "woman_5.obj"));
}
