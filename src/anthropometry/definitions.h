// The measurement set as data (data/measurements.json, compiled in): for each measurement,
// the points or joints that set its level and direction, the body part it is taken on, the
// rule that finds its level from the body's shape, and whether a tape (convex hull) or a
// contour gives its length. docs/measurements.md explains the fields.
#pragma once
#include <string>
#include <string_view>
#include <vector>

namespace bodyspace::anthropometry {

enum class MeasurementKind {
  height,      ///< a point's height above the floor
  girth,       ///< around a body part, in a plane
  distance,    ///< straight, between two points
  path,        ///< a polyline through points
  arc,         ///< along the body's midline profile, between two levels
  back_width,  ///< across the back between the folds where the arms meet it
};

enum class PlaneKind {
  horizontal,     ///< normal +y
  perpendicular,  ///< normal along the part's first segment (a limb's axis)
  through,        ///< containing two points and the x axis (the neck's base)
};

enum class LevelRule { at, midway, narrowest, widest, front_most, back_most, fold_below };

/// A point of a body, as written in the data ("joint:neck01:head", "crotch +0.03", ...):
/// `expression` without the offset, which moves the level along the plane's normal.
struct PointRef {
  std::string expression;
  double offset = 0;
};

struct LevelSpec {
  LevelRule rule = LevelRule::at;
  PointRef at, from, to;
};

struct MeasurementDefinition {
  std::string name;
  MeasurementKind kind = MeasurementKind::height;
  std::vector<std::string> aliases;
  std::string standard;     ///< the clause of ISO 8559-1 / ISO 7250-1 it follows
  std::string description;
  // height: point. distance: from, to. path: through.
  PointRef point;
  std::vector<PointRef> through;
  // girth, back_width, arc:
  PlaneKind plane = PlaneKind::horizontal;
  LevelSpec level;
  std::vector<PointRef> part;  ///< the part's axis: the loop measured is the one around it
  bool tape = true;
  // arc: the sagittal plane through plane_at, the profile between the levels from and to.
  PointRef plane_at;
  std::string side;  ///< "back", "front", "all"
};

/// Parses a measurement set. \throw Error(input) naming `source` and the measurement (or
/// field) at fault: unknown kinds, rules or planes, a missing field, a name used twice.
std::vector<MeasurementDefinition> parse_definitions(std::string_view json, std::string_view source);

/// The project's set (data/measurements.json).
const std::vector<MeasurementDefinition>& default_definitions();

/// The definition named `name` or one of its aliases (waist -> waist_girth, the names of
/// the old circumference()). \throw Error(usage) listing the known names when none is.
const MeasurementDefinition& find_definition(const std::vector<MeasurementDefinition>& set, std::string_view name);

std::string_view to_string(MeasurementKind kind);

}  // namespace bodyspace::anthropometry
