#include "render/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/errors.h"
#include "render/digits.h"

namespace bodyspace::render {
namespace {
void text(Image& img, int x, int y, const std::string& s, int scale, Rgb color) { draw_digits(img, x, y, s, scale, color); }

void line(Image& img, double x0, double y0, double x1, double y1, Rgb color, int thick) {
  const int steps = static_cast<int>(std::max(std::abs(x1 - x0), std::abs(y1 - y0))) + 1;
  for (int s = 0; s <= steps; ++s) {
    const double t = static_cast<double>(s) / steps;
    const int x = static_cast<int>(std::lround(x0 + t * (x1 - x0))), y = static_cast<int>(std::lround(y0 + t * (y1 - y0)));
    for (int dy = -thick / 2; dy <= thick / 2; ++dy)
      for (int dx = -thick / 2; dx <= thick / 2; ++dx)
        if (x + dx >= 0 && y + dy >= 0 && x + dx < img.width() && y + dy < img.height()) img.at(x + dx, y + dy) = color;
  }
}

std::string label(double v, double step) {
  char buf[32];
  const int decimals = step >= 1 ? 0 : step >= 0.1 ? 1 : step >= 0.01 ? 2 : 3;
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

double nice_step(double range) {
  const double raw = range / 5, mag = std::pow(10, std::floor(std::log10(raw)));
  for (double f : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (f * mag >= raw) return f * mag;
  return 10 * mag;
}
}  // namespace

Image plot_panels(const std::vector<Panel>& panels, int panel_width, int height) {
  if (panels.empty()) throw_usage("nothing to plot");
  Image img(panel_width * static_cast<int>(panels.size()), height);
  const Rgb axis{60, 60, 60}, grid{225, 225, 225};
  for (size_t p = 0; p < panels.size(); ++p) {
    double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
    for (const Series& s : panels[p].series) {
      if (s.x.empty() || s.x.size() != s.y.size()) throw_usage("a plot series is empty or its x and y differ in length");
      for (size_t i = 0; i < s.x.size(); ++i) {
        xmin = std::min(xmin, s.x[i]), xmax = std::max(xmax, s.x[i]);
        ymin = std::min(ymin, s.y[i]), ymax = std::max(ymax, s.y[i]);
      }
    }
    if (panels[p].y_from_zero) ymin = std::min(0.0, ymin);
    if (xmax <= xmin) xmax = xmin + 1;
    if (ymax <= ymin) ymax = ymin + 1;
    const double ystep = nice_step(ymax - ymin), xstep = nice_step(xmax - xmin);
    ymin = std::floor(ymin / ystep) * ystep;
    ymax = std::ceil(ymax / ystep) * ystep;
    const int left = static_cast<int>(p) * panel_width + 56, right = (static_cast<int>(p) + 1) * panel_width - 16, top = 16,
              bottom = height - 34;
    auto X = [&](double x) { return left + (x - xmin) / (xmax - xmin) * (right - left); };
    auto Y = [&](double y) { return bottom - (y - ymin) / (ymax - ymin) * (bottom - top); };
    for (double y = ymin; y <= ymax + 1e-9 * ystep; y += ystep) {
      line(img, left, Y(y), right, Y(y), grid, 1);
      const std::string l = label(y, ystep);
      text(img, left - 6 - static_cast<int>(l.size()) * 8, static_cast<int>(Y(y)) - 5, l, 2, axis);
    }
    for (double x = std::ceil(xmin / xstep) * xstep; x <= xmax + 1e-9 * xstep; x += xstep) {
      line(img, X(x), bottom, X(x), bottom + 4, axis, 1);
      const std::string l = label(x, xstep);
      text(img, static_cast<int>(X(x)) - static_cast<int>(l.size()) * 4, bottom + 8, l, 2, axis);
    }
    line(img, left, top, left, bottom, axis, 1);
    line(img, left, bottom, right, bottom, axis, 1);
    for (const Series& s : panels[p].series)
      for (size_t i = 1; i < s.x.size(); ++i) line(img, X(s.x[i - 1]), Y(s.y[i - 1]), X(s.x[i]), Y(s.y[i]), s.color, 3);
  }
  return img;
}

}  // namespace bodyspace::render
