// Line plots as PNG pictures: panels side by side, each with its own axes, tick values
// (a built-in 3x5 pixel digit font, so no font library is needed) and one or more series.
// Enough to look at a model's evaluation curves; titles go in the file name and the CSV.
#pragma once
#include <string>
#include <vector>

#include "common/image.h"

namespace bodyspace::render {

struct Series {
  std::vector<double> x, y;
  Rgb color{30, 90, 200};
};

struct Panel {
  std::vector<Series> series;
  bool y_from_zero = true;
};

/// \throw Error(usage) when a series is empty or its x and y differ in length.
Image plot_panels(const std::vector<Panel>& panels, int panel_width = 420, int height = 320);

}  // namespace bodyspace::render
