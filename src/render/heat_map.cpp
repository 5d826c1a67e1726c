#include "render/heat_map.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/errors.h"
#include "render/digits.h"

namespace bodyspace::render {
namespace {

Rgb ramp(double t) {
  // A perceptually ordered ramp (after viridis, with red for the top): blue, teal, green,
  // yellow, red.
  static const double stops[5][3] = {{40, 30, 120}, {30, 120, 150}, {60, 180, 90}, {240, 220, 40}, {220, 40, 30}};
  t = std::clamp(t, 0.0, 1.0) * 4;
  const int i = std::min(3, static_cast<int>(t));
  const double f = t - i;
  auto mix = [&](int c) { return static_cast<std::uint8_t>(std::lround(stops[i][c] + f * (stops[i + 1][c] - stops[i][c]))); };
  return {mix(0), mix(1), mix(2)};
}

}  // namespace

mesh::Colors value_colors(const Eigen::VectorXd& values, double max) {
  mesh::Colors c(values.size(), 3);
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    const Rgb r = ramp(max > 0 ? values(i) / max : 0);
    c(i, 0) = r.r, c(i, 1) = r.g, c(i, 2) = r.b;
  }
  return c;
}

Image with_colour_bar(const Image& picture, double max) {
  const int bar_w = 24, margin = 16, label_w = 60, h = picture.height();
  Image out(picture.width() + margin + bar_w + label_w, h, {255, 255, 255});
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < picture.width(); ++x) out.at(x, y) = picture.at(x, y);
  const int top = 20, bottom = h - 20, x0 = picture.width() + margin;
  for (int y = top; y <= bottom; ++y) {
    const Rgb c = ramp(static_cast<double>(bottom - y) / std::max(1, bottom - top));
    for (int x = x0; x < x0 + bar_w; ++x) out.at(x, y) = c;
  }
  for (int k = 0; k <= 4; ++k) {
    const double v = max * k / 4;
    const int y = bottom - (bottom - top) * k / 4;
    char label[32];
    std::snprintf(label, sizeof label, v >= 10 || v == 0 ? "%.0f" : "%.1f", v);
    for (int x = x0 + bar_w; x < x0 + bar_w + 5; ++x) out.at(x, y) = {0, 0, 0};
    draw_digits(out, x0 + bar_w + 8, y - 5, label, 2, {0, 0, 0});
  }
  return out;
}

Image error_heat_map(const mesh::Points& body, const mesh::Points& truth, const mesh::Triangles& triangles, double max_mm,
                     const ViewOptions& options) {
  if (body.rows() != truth.rows()) throw_usage("the body and its truth have different vertex counts");
  const Eigen::VectorXd d = 1000 * (body - truth).rowwise().norm();
  return with_colour_bar(render_bodies({body}, triangles, options, {value_colors(d, max_mm)}), max_mm);
}

Image model_sheet(const body::ShapeModel& m, const mesh::Triangles& triangles, int components, double k, int row_height) {
  components = std::min(components, m.component_count());
  if (components < 1) throw_usage("the model has no components to show");
  std::vector<Image> rows;
  ViewOptions o;
  o.height = row_height;
  o.views = {View::front};
  for (int c = 0; c < components; ++c) {
    std::vector<mesh::Points> bodies;
    for (double s : {-k, 0.0, k}) {
      Eigen::VectorXd w = Eigen::VectorXd::Zero(c + 1);
      w(c) = s * std::sqrt(m.variances(c));
      bodies.push_back(m.body(w));
    }
    rows.push_back(render_bodies(bodies, triangles, o));
  }
  int width = 0;
  for (const auto& r : rows) width = std::max(width, r.width());
  const int label_w = 40;
  Image out(width + label_w, row_height * components, {255, 255, 255});
  for (int c = 0; c < components; ++c) {
    draw_digits(out, 8, c * row_height + row_height / 2 - 10, std::to_string(c + 1), 4, {0, 0, 0});
    for (int y = 0; y < rows[static_cast<std::size_t>(c)].height(); ++y)
      for (int x = 0; x < rows[static_cast<std::size_t>(c)].width(); ++x)
        out.at(label_w + x, c * row_height + y) = rows[static_cast<std::size_t>(c)].at(x, y);
  }
  return out;
}

}  // namespace bodyspace::render
