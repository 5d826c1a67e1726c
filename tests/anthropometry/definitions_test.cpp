// The measurement set is data: the project's parses into at least the 24 measurements of
// issue 18, each name and alias is found, and a malformed set is refused naming the
// measurement and the field at fault.
#include <catch2/catch.hpp>

#include <set>

#include "anthropometry/definitions.h"
#include "common/errors.h"

using namespace bodyspace;
using namespace bodyspace::anthropometry;
using Catch::Matchers::Contains;

namespace {
std::string refusal(const std::string& json) {
  try {
    parse_definitions(json, "set.json");
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::input);
    return e.what();
  }
  FAIL("accepted: " << json);
  return {};
}
}  // namespace

TEST_CASE("the project's measurement set: heights, girths, lengths and breadths after ISO 8559-1", "[anthropometry]") {
  const auto& set = default_definitions();
  CHECK(set.size() >= 24);
  std::set<MeasurementKind> kinds;
  for (const auto& d : set) {
    kinds.insert(d.kind);
    CHECK_FALSE(d.description.empty());
    CHECK_THAT(d.standard, Contains("ISO"));
  }
  CHECK(kinds.size() == 6);
  for (const char* name : {"stature", "cervicale_height", "acromion_height", "waist_height", "hip_height", "crotch_height", "knee_height",
                           "neck_girth", "chest_girth", "underbust_girth", "waist_girth", "high_hip_girth", "hip_girth", "thigh_girth",
                           "knee_girth", "calf_girth", "ankle_girth", "upper_arm_girth", "elbow_girth", "wrist_girth", "head_girth",
                           "shoulder_breadth", "across_back", "arm_length", "back_length", "crotch_length"})
    CHECK(find_definition(set, name).name == name);
  // The names circumference() knew, and the tailor's, are aliases.
  CHECK(find_definition(set, "waist").name == "waist_girth");
  CHECK(find_definition(set, "bust").name == "chest_girth");
  CHECK(find_definition(set, "inside_leg").name == "crotch_height");
  try {
    find_definition(set, "waistline");
    FAIL("found");
  } catch (const Error& e) {
    CHECK(e.kind() == ErrorKind::usage);
    CHECK_THAT(e.what(), Contains("no measurement named 'waistline'") && Contains("waist_girth") && Contains("crotch_length"));
  }
}

TEST_CASE("a malformed measurement set is refused naming the measurement and its field", "[anthropometry]") {
  CHECK_THAT(refusal("{"), Contains("set.json: not JSON"));
  CHECK_THAT(refusal(R"({"m": []})"), Contains("a list 'measurements'"));
  CHECK_THAT(refusal(R"({"measurements": [{"kind": "height", "point": "crotch", "description": "x"}]})"),
             Contains("measurement 1: lacks the field 'name'"));
  CHECK_THAT(refusal(R"({"measurements": [{"name": "a", "kind": "volume", "description": "x"}]})"),
             Contains("measurement 'a': unknown kind 'volume'"));
  CHECK_THAT(refusal(R"({"measurements": [{"name": "a", "kind": "height", "description": "x"}]})"),
             Contains("measurement 'a': lacks the field 'point'"));
  CHECK_THAT(refusal(R"({"measurements": [{"name": "a", "kind": "height", "point": "crotch 0.02", "description": "x"}]})"),
             Contains("'0.02' is not an offset like +0.02"));
  CHECK_THAT(refusal(R"({"measurements": [{"name": "g", "kind": "girth", "plane": "oblique", "part": ["crotch", "crotch"], "description": "x"}]})"),
             Contains("measurement 'g': unknown plane 'oblique'"));
  CHECK_THAT(refusal(R"({"measurements": [{"name": "g", "kind": "girth", "plane": "horizontal", "part": ["crotch", "crotch"],
                                           "level": {"rule": "lowest", "at": "crotch"}, "description": "x"}]})"),
             Contains("measurement 'g': unknown level rule 'lowest'"));
  CHECK_THAT(refusal(R"({"measurements": [{"name": "g", "kind": "girth", "plane": "horizontal", "part": ["crotch"],
                                           "level": {"rule": "at", "at": "crotch"}, "description": "x"}]})"),
             Contains("field 'part' needs at least 2 points"));
  CHECK_THAT(refusal(R"({"measurements": [{"name": "a", "kind": "height", "point": "crotch", "description": "x"},
                                          {"name": "b", "kind": "height", "point": "crotch", "description": "x", "aliases": ["a"]}]})"),
             Contains("measurement 'b': the name 'a' is used twice"));
}
