// The test runner: Catch2 with floating-point traps on invalid operations, so that a NaN
// produced anywhere in the library fails the test that produced it.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include <cfenv>

int main(int argc, char* argv[]) {
  feenableexcept(FE_INVALID | FE_DIVBYZERO);
  return Catch::Session().run(argc, argv);
}
