// A measurement's picture: the body in three views with the measurement's path drawn on it
// (docs/measurements.md shows one for each of the set), and its name and value in cm.
#pragma once
#include <string>
#include <vector>

#include "anthropometry/measurer.h"
#include "common/image.h"
#include "mesh/mesh.h"

namespace bodyspace::render {

/// \throw Error(usage) when the body does not match the triangles.
Image measurement_picture(const mesh::Points& body, const mesh::Triangles& triangles, const anthropometry::MeasurementDefinition& definition,
                          const anthropometry::Traced& traced, int height = 360);

/// Every measurement of a set on one body: a panel each, numbered from 1 in the set's order,
/// in rows of `columns`; each in the view that shows it best (heights and profiles from the
/// side, the back's width from behind, the rest from the front).
Image measurement_sheet(const mesh::Points& body, const mesh::Triangles& triangles, const std::vector<anthropometry::MeasurementDefinition>& set,
                        const std::vector<anthropometry::Traced>& traced, int columns = 7, int panel_height = 260);

}  // namespace bodyspace::render
