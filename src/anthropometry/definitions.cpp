#include "anthropometry/definitions.h"

#include <cstdlib>
#include <set>

#include <nlohmann/json.hpp>

#include "common/embedded.h"
#include "common/errors.h"

namespace bodyspace::anthropometry {
namespace {

using nlohmann::json;

struct Reader {
  std::string where;  // "SOURCE: measurement 'NAME'"

  [[noreturn]] void fail(const std::string& what) const { throw_input(where + ": " + what); }

  std::string text(const json& j, const char* field, bool required = true) const {
    if (!j.contains(field)) {
      if (required) fail("lacks the field '" + std::string(field) + "'");
      return {};
    }
    if (!j[field].is_string()) fail("field '" + std::string(field) + "' is not a string");
    return j[field].get<std::string>();
  }

  // "EXPR" or "EXPR +0.02" / "EXPR -0.1".
  PointRef point(const std::string& written, const char* field) const {
    PointRef p;
    const auto space = written.find(' ');
    p.expression = written.substr(0, space);
    if (p.expression.empty()) fail("field '" + std::string(field) + "' names no point");
    if (space != std::string::npos) {
      const std::string offset = written.substr(space + 1);
      char* end = nullptr;
      p.offset = std::strtod(offset.c_str(), &end);
      if (offset.empty() || (offset[0] != '+' && offset[0] != '-') || end != offset.c_str() + offset.size())
        fail("field '" + std::string(field) + "': '" + offset + "' is not an offset like +0.02 (metres)");
    }
    return p;
  }
  PointRef point(const json& j, const char* field) const { return point(text(j, field), field); }

  std::vector<PointRef> points(const json& j, const char* field, std::size_t at_least) const {
    if (!j.contains(field) || !j[field].is_array()) fail("field '" + std::string(field) + "' must be a list of points");
    std::vector<PointRef> out;
    for (const auto& e : j[field]) {
      if (!e.is_string()) fail("field '" + std::string(field) + "' holds something other than a point");
      out.push_back(point(e.get<std::string>(), field));
    }
    if (out.size() < at_least) fail("field '" + std::string(field) + "' needs at least " + std::to_string(at_least) + " points");
    return out;
  }
};

MeasurementKind kind_of(const Reader& r, const std::string& k) {
  if (k == "height") return MeasurementKind::height;
  if (k == "girth") return MeasurementKind::girth;
  if (k == "distance") return MeasurementKind::distance;
  if (k == "path") return MeasurementKind::path;
  if (k == "arc") return MeasurementKind::arc;
  if (k == "back_width") return MeasurementKind::back_width;
  r.fail("unknown kind '" + k + "' (known: height, girth, distance, path, arc, back_width)");
}

PlaneKind plane_of(const Reader& r, const std::string& p) {
  if (p == "horizontal") return PlaneKind::horizontal;
  if (p == "perpendicular") return PlaneKind::perpendicular;
  if (p == "through") return PlaneKind::through;
  r.fail("unknown plane '" + p + "' (known: horizontal, perpendicular, through)");
}

LevelSpec level_of(const Reader& r, const json& j) {
  if (!j.is_object()) r.fail("field 'level' must be an object");
  LevelSpec l;
  const std::string rule = r.text(j, "rule");
  if (rule == "at") {
    l.rule = LevelRule::at;
    l.at = r.point(j, "at");
    return l;
  }
  if (rule == "midway") l.rule = LevelRule::midway;
  else if (rule == "narrowest") l.rule = LevelRule::narrowest;
  else if (rule == "widest") l.rule = LevelRule::widest;
  else if (rule == "front_most") l.rule = LevelRule::front_most;
  else if (rule == "back_most") l.rule = LevelRule::back_most;
  else if (rule == "fold_below") l.rule = LevelRule::fold_below;
  else r.fail("unknown level rule '" + rule + "' (known: at, midway, narrowest, widest, front_most, back_most, fold_below)");
  l.from = r.point(j, "from");
  l.to = r.point(j, "to");
  return l;
}

MeasurementDefinition definition_of(const json& j, const std::string& source, std::size_t index) {
  Reader r{source + ": measurement " + std::to_string(index + 1)};
  if (!j.is_object()) r.fail("is not an object");
  MeasurementDefinition d;
  d.name = r.text(j, "name");
  r.where = source + ": measurement '" + d.name + "'";
  d.kind = kind_of(r, r.text(j, "kind"));
  d.standard = r.text(j, "standard", false);
  d.description = r.text(j, "description");
  if (j.contains("aliases")) {
    if (!j["aliases"].is_array()) r.fail("field 'aliases' must be a list of names");
    for (const auto& a : j["aliases"]) {
      if (!a.is_string()) r.fail("field 'aliases' holds something other than a name");
      d.aliases.push_back(a.get<std::string>());
    }
  }
  if (j.contains("tape")) {
    if (!j["tape"].is_boolean()) r.fail("field 'tape' must be true (a tape: the convex hull) or false (the contour)");
    d.tape = j["tape"].get<bool>();
  }
  switch (d.kind) {
    case MeasurementKind::height: d.point = r.point(j, "point"); break;
    case MeasurementKind::distance: d.through = {r.point(j, "from"), r.point(j, "to")}; break;
    case MeasurementKind::path: d.through = r.points(j, "through", 2); break;
    case MeasurementKind::girth:
    case MeasurementKind::back_width:
      d.plane = plane_of(r, r.text(j, "plane"));
      d.part = r.points(j, "part", 2);
      if (d.plane == PlaneKind::through) {
        d.through = r.points(j, "through", 2);
        if (d.through.size() != 2) r.fail("a plane 'through' names exactly two points");
      } else {
        if (!j.contains("level")) r.fail("lacks the field 'level'");
        d.level = level_of(r, j["level"]);
      }
      if (d.kind == MeasurementKind::back_width && d.plane != PlaneKind::horizontal) r.fail("a back_width is taken in a horizontal plane");
      break;
    case MeasurementKind::arc:
      d.plane_at = r.point(j, "plane_at");
      d.part = r.points(j, "part", 2);
      d.level.from = r.point(j, "from");
      d.level.to = r.point(j, "to");
      d.side = r.text(j, "side");
      if (d.side != "back" && d.side != "front" && d.side != "all") r.fail("side '" + d.side + "' is not back, front or all");
      break;
  }
  return d;
}

}  // namespace

std::vector<MeasurementDefinition> parse_definitions(std::string_view text, std::string_view source) {
  const std::string src(source);
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    throw_input(src + ": not JSON: " + e.what());
  }
  if (!doc.is_object() || !doc.contains("measurements") || !doc["measurements"].is_array())
    throw_input(src + ": expected an object with a list 'measurements'");
  std::vector<MeasurementDefinition> out;
  std::set<std::string> names;
  for (std::size_t i = 0; i < doc["measurements"].size(); ++i) {
    MeasurementDefinition d = definition_of(doc["measurements"][i], src, i);
    for (const std::string& n : d.aliases)
      if (!names.insert(n).second) throw_input(src + ": measurement '" + d.name + "': the name '" + n + "' is used twice");
    if (!names.insert(d.name).second) throw_input(src + ": the name '" + d.name + "' is used twice");
    out.push_back(std::move(d));
  }
  return out;
}

const std::vector<MeasurementDefinition>& default_definitions() {
  static const std::vector<MeasurementDefinition> set = parse_definitions(embedded::measurements_json(), "data/measurements.json");
  return set;
}

const MeasurementDefinition& find_definition(const std::vector<MeasurementDefinition>& set, std::string_view name) {
  for (const auto& d : set) {
    if (d.name == name) return d;
    for (const auto& a : d.aliases)
      if (a == name) return d;
  }
  std::string known;
  for (const auto& d : set) known += (known.empty() ? "" : ", ") + d.name;
  throw_usage("no measurement named '" + std::string(name) + "' (known: " + known + ")");
}

std::string_view to_string(MeasurementKind kind) {
  switch (kind) {
    case MeasurementKind::height: return "height";
    case MeasurementKind::girth: return "girth";
    case MeasurementKind::distance: return "distance";
    case MeasurementKind::path: return "path";
    case MeasurementKind::arc: return "arc";
    case MeasurementKind::back_width: return "back_width";
  }
  return "?";
}

}  // namespace bodyspace::anthropometry
