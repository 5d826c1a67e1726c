// The test runner: Catch2 with floating-point traps on invalid operations, so that a NaN
// produced anywhere in the library fails the test that produced it. What the program caches
// between runs (common/cache_folder.h) goes to the build folder, shared by the tests and the
// CLI they start, never to the user's own cache.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include <cfenv>
#include <cstdlib>
#include <string>

int main(int argc, char* argv[]) {
  feenableexcept(FE_INVALID | FE_DIVBYZERO);
  if (!std::getenv("BODYSPACE_CACHE_DIR")) setenv("BODYSPACE_CACHE_DIR", (std::string(BODYSPACE_BINARY_DIR) + "/test-cache").c_str(), 1);
  return Catch::Session().run(argc, argv);
}
