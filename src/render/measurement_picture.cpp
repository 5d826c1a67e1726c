#include "render/measurement_picture.h"

#include <algorithm>
#include <cmath>

#include "common/errors.h"
#include "common/table.h"
#include "render/digits.h"
#include "render/shaded_view.h"

namespace bodyspace::render {

namespace {

// Girths go round the body: their far side is hidden. A caliper's line or a profile on the
// midline is drawn over the skin.
std::vector<Overlay> overlays_for(anthropometry::MeasurementKind kind, const anthropometry::Traced& traced) {
  using anthropometry::MeasurementKind;
  const bool round = kind == MeasurementKind::girth || kind == MeasurementKind::back_width;
  std::vector<Overlay> lines;
  for (const auto& p : traced.paths) lines.push_back({p, {200, 30, 30}, !round});
  return lines;
}

}  // namespace

Image measurement_picture(const mesh::Points& body, const mesh::Triangles& triangles, const anthropometry::MeasurementDefinition& definition,
                          const anthropometry::Traced& traced, int height) {
  ViewOptions o;
  o.height = height;
  o.views = {View::front, View::side, View::back};
  const std::vector<Overlay> lines = overlays_for(definition.kind, traced);
  Image img = render_bodies({body}, triangles, o, {}, {lines});
  if (std::isfinite(traced.value)) draw_digits(img, 8, 8, fixed(100 * traced.value, 1), 2, {60, 60, 60});
  return img;
}

Image measurement_sheet(const mesh::Points& body, const mesh::Triangles& triangles, const std::vector<anthropometry::MeasurementDefinition>& set,
                        const std::vector<anthropometry::Traced>& traced, int columns, int panel_height) {
  if (set.size() != traced.size() || set.empty()) throw_usage("a measurement sheet needs one traced value a measurement");
  std::vector<Image> panels;
  int width = 0;
  for (std::size_t i = 0; i < set.size(); ++i) {
    ViewOptions o;
    o.height = panel_height;
    using anthropometry::MeasurementKind;
    const MeasurementKind k = set[i].kind;
    o.views = {k == MeasurementKind::height || k == MeasurementKind::arc ? View::side
               : k == MeasurementKind::back_width                       ? View::back
                                                                        : View::front};
    panels.push_back(render_bodies({body}, triangles, o, {}, {overlays_for(k, traced[i])}));
    draw_digits(panels.back(), 4, 4, std::to_string(i + 1), 2, {40, 40, 40});
    width = std::max(width, panels.back().width());
  }
  const int rows = (static_cast<int>(panels.size()) + columns - 1) / columns;
  Image sheet(width * std::min(columns, static_cast<int>(panels.size())), rows * panel_height);
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const int x0 = static_cast<int>(i) % columns * width + (width - panels[i].width()) / 2, y0 = static_cast<int>(i) / columns * panel_height;
    for (int y = 0; y < panels[i].height(); ++y)
      for (int x = 0; x < panels[i].width(); ++x) sheet.at(x0 + x, y0 + y) = panels[i].at(x, y);
  }
  return sheet;
}

}  // namespace bodyspace::render
