// The point language of the measurement set: how a PointRef's expression
// (anthropometry/definitions.h) names a point of a body.
//   joint:BONE:END       a joint of the regressed skeleton ("neck01:head")
//   joints:J1,J2,...     the mean of joints
//   landmarks:L1,L2,...  the mean of the template's landmarks
//   points:E1,E2,...     the mean of other expressions of this language
//   level:GIRTH          the level point of a girth measurement (its loop's centroid)
//   top_of_head, crotch, midline, axilla_l, axilla_r, acromion_l, acromion_r, cervicale,
//   suprasternale        points found from the body's shape (anthropometry/measurer.cpp)
// Each expression is parsed once, when a Measurer is made, into a ParsedPoint that the
// per-body work evaluates. Parsing never fails: an expression of no known form parses to
// PointKind::unknown, and taking it is the error "unknown point '...'" (as are a missing
// joint or landmark), so that a set with one bad expression still takes its other
// measurements.
#pragma once
#include <map>
#include <string>
#include <vector>

#include "anthropometry/definitions.h"

namespace bodyspace::anthropometry {

enum class PointKind {
  joint, joints, landmarks, points, level,
  top_of_head, crotch, midline, axilla, acromion, cervicale, suprasternale,
  unknown
};

struct ParsedPoint {
  PointKind kind = PointKind::unknown;
  std::string expression;          ///< as written: what points are cached and reported by
  std::vector<std::string> names;  ///< joint (one), joints, landmarks, points (sub-expressions), level (the girth)
  std::vector<std::string> joint_keys;  ///< joint, joints: the names as the regressor spells them
  std::string side;                ///< axilla, acromion: "L" or "R"
};

/// The regressor's key of a joint written "bone:end": "bone____end".
std::string joint_key(const std::string& written);

/// Parses one expression (never throws; see the top of this file).
ParsedPoint parse_point(const std::string& expression);

/// Every expression a measurement set uses, the nested ones of points: lists included,
/// parsed once.
class PointCatalog {
 public:
  explicit PointCatalog(const std::vector<MeasurementDefinition>& definitions);
  /// The parsed form of `expression`, or nullptr when the set does not use it.
  const ParsedPoint* find(const std::string& expression) const;

 private:
  void add(const std::string& expression);
  std::map<std::string, ParsedPoint> parsed_;
};

}  // namespace bodyspace::anthropometry
