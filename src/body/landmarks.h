// The template's named anatomical landmarks (CAESAR-style marker positions) and the
// documented rule that derives them from the neutral MakeHuman body.
#pragma once
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "mesh/mesh.h"

namespace bodyspace::body {

struct Landmark {
  std::string name;         ///< e.g. "sellion", "acromion_l"
  int vertex = -1;          ///< template vertex id
  std::string description;
};

/// Parses `name,vertex[,description]` CSV (a header line first; `#` lines are comments).
/// \throw Error(input) naming the source and line: wrong field count, duplicate names,
///        a vertex id outside [0, vertex_count).
std::vector<Landmark> parse_landmarks(std::string_view csv, std::string_view source, int vertex_count);

/// The project's landmark set (data/landmarks.csv, compiled in).
std::vector<Landmark> default_landmarks(int vertex_count);

/// One rule of data/landmark_rules.csv. The landmark is, among the template vertices on
/// the rule's side of the midline and within `radius` of the anchor, the one furthest
/// along `direction` (ties: the lowest vertex id). `LR` rules are written for the
/// subject's left (+x) and give `<name>_l` and, mirrored (bones .L -> .R, x negated),
/// `<name>_r`.
struct LandmarkRule {
  std::string name;
  std::string side;        ///< "M" (|x| < 1 mm), "LR"
  std::string anchor;      ///< joint terms `bone:head|tail|mid` joined by '+' (averaged)
  std::string direction;   ///< "dx dy dz" or "bone:NAME" (that bone's head->tail)
  double radius = 0;       ///< metres
  std::string description;
};

/// Parses the rules CSV (`name,side,anchor,direction,radius_m,description`).
std::vector<LandmarkRule> parse_landmark_rules(std::string_view csv, std::string_view source);

/// Applies the rules to a body: `positions` are its template vertices (rows 0..n-1),
/// `bone_heads`/`bone_tails` map bone names to their joint positions on that body.
/// \throw Error(data) naming the rule when its anchor bone is unknown or no vertex qualifies.
std::vector<Landmark> derive_landmarks(const std::vector<LandmarkRule>& rules, const mesh::Points& positions,
                                       const std::map<std::string, Eigen::Vector3d>& bone_heads,
                                       const std::map<std::string, Eigen::Vector3d>& bone_tails);

/// The CSV text of a landmark set (what data/landmarks.csv holds).
std::string landmarks_to_csv(const std::vector<Landmark>& landmarks);

}  // namespace bodyspace::body
