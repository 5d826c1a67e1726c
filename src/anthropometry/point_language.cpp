#include "anthropometry/point_language.h"

#include "common/text.h"

namespace bodyspace::anthropometry {
namespace {

bool starts_with(const std::string& e, const std::string& prefix) { return e.rfind(prefix, 0) == 0; }

// The points found from the body's shape, by their whole expression.
bool parse_shape_point(const std::string& e, ParsedPoint& p) {
  struct Named {
    const char* expression;
    PointKind kind;
    const char* side;
  };
  static const Named kShapePoints[] = {
      {"top_of_head", PointKind::top_of_head, ""}, {"crotch", PointKind::crotch, ""},
      {"midline", PointKind::midline, ""},         {"axilla_l", PointKind::axilla, "L"},
      {"axilla_r", PointKind::axilla, "R"},        {"acromion_l", PointKind::acromion, "L"},
      {"acromion_r", PointKind::acromion, "R"},    {"cervicale", PointKind::cervicale, ""},
      {"suprasternale", PointKind::suprasternale, ""}};
  for (const Named& n : kShapePoints)
    if (e == n.expression) {
      p.kind = n.kind;
      p.side = n.side;
      return true;
    }
  return false;
}

}  // namespace

std::string joint_key(const std::string& written) {
  // "bone:head" in the data; "bone____head" in the regressor.
  const auto colon = written.rfind(':');
  return colon == std::string::npos ? written : written.substr(0, colon) + "____" + written.substr(colon + 1);
}

ParsedPoint parse_point(const std::string& expression) {
  ParsedPoint p;
  p.expression = expression;
  // Prefixed forms, in the order they were always tried ("joint:" before "joints:").
  struct Prefixed {
    const char* prefix;
    PointKind kind;
    bool list;
  };
  static const Prefixed kPrefixed[] = {{"joint:", PointKind::joint, false},
                                       {"joints:", PointKind::joints, true},
                                       {"landmarks:", PointKind::landmarks, true},
                                       {"points:", PointKind::points, true},
                                       {"level:", PointKind::level, false}};
  for (const Prefixed& f : kPrefixed) {
    if (!starts_with(expression, f.prefix)) continue;
    const std::string rest = expression.substr(std::string(f.prefix).size());
    p.kind = f.kind;
    if (f.list) {
      // "" is one empty name, which then fails as a missing joint or landmark would.
      for (std::string_view name : split(rest, ',')) p.names.emplace_back(name);
    } else {
      p.names = {rest};
    }
    if (f.kind == PointKind::joint || f.kind == PointKind::joints)
      for (const std::string& n : p.names) p.joint_keys.push_back(joint_key(n));
    return p;
  }
  if (!parse_shape_point(expression, p)) p.kind = PointKind::unknown;
  return p;
}

PointCatalog::PointCatalog(const std::vector<MeasurementDefinition>& definitions) {
  add("midline");  // the measurer's own use: the sagittal plane of the neck's profile
  for (const MeasurementDefinition& d : definitions) {
    for (const PointRef* r : {&d.point, &d.level.at, &d.level.from, &d.level.to, &d.plane_at}) add(r->expression);
    for (const PointRef& r : d.through) add(r.expression);
    for (const PointRef& r : d.part) add(r.expression);
  }
}

void PointCatalog::add(const std::string& expression) {
  if (parsed_.count(expression)) return;
  ParsedPoint p = parse_point(expression);
  const ParsedPoint& kept = parsed_.emplace(expression, std::move(p)).first->second;
  if (kept.kind == PointKind::points)
    for (const std::string& n : kept.names) add(n);
}

const ParsedPoint* PointCatalog::find(const std::string& expression) const {
  const auto it = parsed_.find(expression);
  return it == parsed_.end() ? nullptr : &it->second;
}

}  // namespace bodyspace::anthropometry
