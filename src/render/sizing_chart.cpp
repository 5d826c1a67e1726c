#include "render/sizing_chart.h"

#include <algorithm>
#include <cmath>

#include "anthropometry/definitions.h"
#include "common/errors.h"
#include "render/digits.h"
#include "render/plot.h"

namespace bodyspace::render {

Image sizing_chart(const app::SizingTable& t, int columns, int panel_width, int panel_height) {
  if (t.measurements.empty() || t.groups.empty()) throw_usage("an empty sizing table has no chart");
  std::vector<Image> panels;
  const auto& defs = anthropometry::default_definitions();
  for (std::size_t m = 0; m < t.measurements.size(); ++m) {
    Panel panel;
    panel.y_from_zero = false;
    for (std::size_t g = 0; g < t.groups.size(); ++g) {
      const app::SizingRow& r = t.rows[m * t.groups.size() + g];
      Series s;
      for (std::size_t p = 0; p < t.percentiles.size(); ++p)
        if (std::isfinite(r.values[p])) s.x.push_back(t.percentiles[p]), s.y.push_back(100 * r.values[p]);
      if (s.x.empty()) continue;
      // Shade by the group's place among those of its sex: darker, older.
      const std::size_t per_sex = t.groups.size() / 2;  // the groups run F bands, then M bands
      const double shade = t.groups.size() > 2 ? static_cast<double>(g % per_sex) / static_cast<double>(per_sex) : 0.0;
      const auto c = static_cast<std::uint8_t>(200 - 140 * shade);
      s.color = r.sex == "M" ? Rgb{30, static_cast<std::uint8_t>(c / 2), c} : r.sex == "F" ? Rgb{c, 40, static_cast<std::uint8_t>(c / 3)} : Rgb{60, 60, 60};
      panel.series.push_back(std::move(s));
    }
    if (panel.series.empty()) continue;
    Image img = plot_panels({panel}, panel_width, panel_height);
    // The measurement's number in the set.
    const auto at = std::find_if(defs.begin(), defs.end(), [&](const auto& d) { return d.name == t.measurements[m]; }) - defs.begin();
    draw_digits(img, panel_width / 2 - 6, 4, std::to_string(at + 1), 2, {40, 40, 40});
    panels.push_back(std::move(img));
  }
  if (panels.empty()) throw_usage("the sizing table holds no values to draw");
  const int w = panels.front().width(), h = panels.front().height();
  const int cols = std::min(columns, static_cast<int>(panels.size())), rows = (static_cast<int>(panels.size()) + cols - 1) / cols;
  Image chart(cols * w, rows * h);
  for (std::size_t i = 0; i < panels.size(); ++i)
    for (int y = 0; y < panels[i].height() && y < h; ++y)
      for (int x = 0; x < panels[i].width() && x < w; ++x)
        chart.at(static_cast<int>(i) % cols * w + x, static_cast<int>(i) / cols * h + y) = panels[i].at(x, y);
  return chart;
}

}  // namespace bodyspace::render
