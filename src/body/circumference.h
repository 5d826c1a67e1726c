// Girths as a tape measure takes them: a horizontal slice of the body at a level that
// template landmarks define, the slice's loop around the part being measured, and the
// perimeter of that loop's convex hull (a tape spans the hollows of a loop; it does not
// follow them).
#pragma once
#include <string>
#include <vector>

#include "body/landmarks.h"
#include "mesh/mesh.h"

namespace bodyspace::body {

/// The girths bodyspace knows, and the landmarks that place them.
struct GirthDefinition {
  std::string name;                  ///< "waist", "hip", ...
  std::vector<std::string> level;    ///< the slice's height: the mean height of these landmarks
  std::vector<std::string> anchor;   ///< the loop measured: the one around (or nearest) their mean
  std::string description;
};
const std::vector<GirthDefinition>& girth_definitions();

/// The girth `name` of a body (metres). `landmarks` are the template's (vertex ids into
/// `positions`). \throw Error(usage) naming the known girths when `name` is unknown, and
/// Error(data) when the template lacks a landmark it needs or the slice misses the body.
double circumference(const mesh::Points& positions, const mesh::Triangles& triangles, const std::vector<Landmark>& landmarks,
                     const std::string& name);

}  // namespace bodyspace::body
