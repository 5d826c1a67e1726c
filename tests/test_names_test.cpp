// ctest runs each Catch test case by name (catch_discover_tests). A ';' in a name is CMake's
// list separator: the name is split, and each piece filters for a test that does not exist,
// which then "passes" having run nothing. Ten test cases were lost that way once.
#include <catch2/catch.hpp>

TEST_CASE("every test case's name survives ctest: no semicolons", "[meta]") {
  const auto& all = Catch::getRegistryHub().getTestCaseRegistry().getAllTests();
  CHECK(all.size() > 100);
  for (const auto& test : all) {
    INFO(test.getTestCaseInfo().name);
    CHECK(test.getTestCaseInfo().name.find(';') == std::string::npos);
  }
}
