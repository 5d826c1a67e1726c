#include <catch2/catch.hpp>

#include "common/errors.h"
#include "query/parser.h"
#include "query/source.h"

using namespace bodyspace;

TEST_CASE("a query error carries its place as data, and whoever shows it draws the caret", "[query][errors]") {
  const query::Source src("SELECT 1;\nCREATE MODEL m OPTIONS (components = x) AS SELECT * FROM bodies", "q.sql");
  try {
    query::parse_statement(src, 10, src.text().size());
    FAIL("no error");
  } catch (const Error& e) {
    REQUIRE(e.location());
    const SourceLocation& at = *e.location();
    CHECK(e.kind() == ErrorKind::query);
    CHECK(at.source == "q.sql");
    CHECK(at.line == 2);
    CHECK(at.column == src.position(at.offset).column);
    CHECK(src.text().substr(at.offset, 1) == "x");
    CHECK(at.line_text == "CREATE MODEL m OPTIONS (components = x) AS SELECT * FROM bodies");
    // what() is one line that starts with the place; the message alone has none of it.
    CHECK(std::string(e.what()).rfind("q.sql:2:" + std::to_string(at.column) + ": ", 0) == 0);
    CHECK(std::string(e.what()).find('\n') == std::string::npos);
    CHECK(e.message().find("q.sql") == std::string::npos);
    CHECK(caret_lines(at) == "  " + at.line_text + "\n  " + std::string(static_cast<size_t>(at.column - 1), ' ') + "^");
    CHECK(describe(e) == std::string(e.what()) + "\n" + caret_lines(at));
  }
}

TEST_CASE("the caret keeps tabs under the column", "[query][errors]") {
  const SourceLocation at{"t", 3, 1, 4, "\tab c"};
  CHECK(caret_lines(at) == "  \tab c\n  \t  ^");
}
