// MakeHuman's shape space (app/makehuman_space.h): built from the project's population, kept
// in the cache folder, read back exactly, and made again when its entry is damaged.
#include <catch2/catch.hpp>

#include "app/makehuman_space.h"
#include "common/errors.h"
#include "common/file_util.h"
#include "helpers.h"

using namespace bodyspace;

namespace {
bool same_space(const body::ShapeModel& a, const body::ShapeModel& b) {
  // Eigen's == asserts equal sizes (in a build with assertions: the sanitizer build's).
  if (a.mean.size() != b.mean.size() || a.components.cols() != b.components.cols() || a.components.rows() != b.components.rows())
    return false;
  return a.mean == b.mean && a.components == b.components && a.variances == b.variances && a.total_variance == b.total_variance &&
         a.training_count == b.training_count;
}
std::filesystem::path only_entry(const std::filesystem::path& folder) {
  std::vector<std::filesystem::path> entries;
  for (const auto& e : std::filesystem::directory_iterator(folder)) entries.push_back(e.path());
  REQUIRE(entries.size() == 1);
  return entries.front();
}
}  // namespace

TEST_CASE("MakeHuman's shape space: a PCA of the population of one sex, kept and read back exactly, a damaged entry made again",
          "[fit][data]") {
  auto& model = test::makehuman();
  const test::TempDir dir;
  const std::filesystem::path folder = dir / "cache";
  const app::MakeHumanSpaceOptions small{4, 2};  // small: the sanitizer build makes it six times
  const body::ShapeModel made = app::makehuman_space(model, 'F', small, folder);
  CHECK(made.component_count() == 2);
  CHECK(made.training_count == 4);
  CHECK(made.vertex_count() == model.body_template().vertex_count());
  CHECK(made.variances(0) >= made.variances(1));
  // Women's and men's spaces differ, and building without a cache gives the same space.
  CHECK_FALSE(same_space(app::makehuman_space(model, 'M', small, {}), made));
  CHECK(same_space(app::makehuman_space(model, 'F', small, {}), made));
  // Kept (one entry), and read back the same to the bit.
  std::filesystem::remove_all(folder);
  CHECK(same_space(app::makehuman_space(model, 'F', small, folder), made));
  const std::filesystem::path entry = only_entry(folder);
  CHECK(same_space(app::makehuman_space(model, 'F', small, folder), made));
  // One flipped bit deep in a component passes every range check: the hash catches it, the
  // space is made again and the entry replaced.
  const std::string whole = read_file(entry);
  std::string bad = whole;
  bad[bad.size() / 2] = static_cast<char>(bad[bad.size() / 2] ^ 4);
  test::write_text(entry, bad);
  CHECK(same_space(app::makehuman_space(model, 'F', small, folder), made));
  CHECK(read_file(entry) == whole);
  test::write_text(entry, whole.substr(0, 100));
  CHECK(same_space(app::makehuman_space(model, 'F', small, folder), made));
  // Other settings, another entry.
  CHECK_FALSE(same_space(app::makehuman_space(model, 'F', {4, 1}, folder), made));
  CHECK(std::distance(std::filesystem::directory_iterator(folder), std::filesystem::directory_iterator()) == 2);
  // What cannot be built is said.
  CHECK_THROWS_WITH(app::makehuman_space(model, 'X', small, folder), Catch::Contains("sex F or M"));
  CHECK_THROWS_WITH(app::makehuman_space(model, 'F', {4, 4}, folder), Catch::Contains("1 to bodies - 1 components"));
  CHECK_THROWS_WITH(app::makehuman_space(model, 'F', {1, 1}, folder), Catch::Contains("at least 2 bodies"));
}
