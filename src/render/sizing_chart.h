// A sizing table as a picture: a panel a measurement (numbered as in the set, docs/
// measurements.md), its value in cm against the percentile, a line a group: women red, men
// blue, darker for older bands.
#pragma once
#include "app/sizing.h"
#include "common/image.h"

namespace bodyspace::render {

/// \throw Error(usage) for an empty table.
Image sizing_chart(const app::SizingTable& table, int columns = 6, int panel_width = 260, int panel_height = 200);

}  // namespace bodyspace::render
