#include "render/shaded_view.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/errors.h"
#include "mesh/geometry.h"

namespace bodyspace::render {
namespace {

// Screen axes for a view: image x, image up, and depth towards the viewer.
struct Axes {
  Eigen::Vector3d right, up, toward;
};
Axes axes_for(View v) {
  switch (v) {
    case View::front: return {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};   // looking at the face (+z towards us)
    case View::side: return {{0, 0, 1}, {0, 1, 0}, {-1, 0, 0}};   // the subject's right side
    case View::back: return {{-1, 0, 0}, {0, 1, 0}, {0, 0, -1}};
  }
  return {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
}

// Lines two pixels wide, shown where they lie on or in front of the skin (within 1.5 cm: a
// tape on the body's far side is hidden, one on the near side is not lost in the shading).
template <typename ToScreen>
void draw_overlays(Image& img, const std::vector<float>& depth, const std::vector<Overlay>& overlays, ToScreen to_screen) {
  for (const Overlay& line : overlays)
    for (std::size_t i = 1; i < line.points.size(); ++i) {
      const Eigen::Vector3d a = to_screen(line.points[i - 1]), b = to_screen(line.points[i]);
      const int steps = std::max(1, static_cast<int>(std::ceil((b - a).head<2>().norm() * 2)));
      for (int k = 0; k <= steps; ++k) {
        const Eigen::Vector3d q = a + (b - a) * (static_cast<double>(k) / steps);
        for (int dy = 0; dy < 2; ++dy)
          for (int dx = 0; dx < 2; ++dx) {
            const int x = static_cast<int>(q(0)) + dx, y = static_cast<int>(q(1)) + dy;
            if (x < 0 || y < 0 || x >= img.width() || y >= img.height()) continue;
            if (!line.on_top && q(2) < depth[static_cast<size_t>(y) * static_cast<size_t>(img.width()) + static_cast<size_t>(x)] - 0.015) continue;
            img.at(x, y) = line.color;
          }
      }
    }
}

void check_render_inputs(const std::vector<mesh::Points>& bodies, const mesh::Triangles& triangles, const ViewOptions& o) {
  if (bodies.empty()) throw_usage("nothing to render");
  if (o.views.empty()) throw_usage("no view to render");
  for (const auto& b : bodies)
    if (b.rows() != bodies.front().rows()) throw_usage("all bodies must share one topology to be rendered together");
  if (bodies.front().rows() == 0 || triangles.rows() == 0) throw_input("nothing to render: the mesh has no triangles");
}

// Pixels per metre, one scale for all: the tallest body (or scale_height_m) fills 90% of the height.
double render_scale(const std::vector<mesh::Points>& bodies, const ViewOptions& o) {
  double tallest = 0;
  for (const auto& b : bodies) tallest = std::max(tallest, mesh::bounding_box(b).extent()(1));
  if (o.scale_height_m > 0) tallest = o.scale_height_m;
  return 0.9 * o.height / std::max(tallest, 1e-9);
}

// One body in one view, side by side with the others in the image.
struct BodyPanel {
  const mesh::Points* body;
  const mesh::Colors* colors;
  const std::vector<Overlay>* overlays;
  View view;
  double centre;  // horizontal centre in model units
  int width;      // pixels
};

// Each body in each view, in that order, each panel as wide as the body in that view.
std::vector<BodyPanel> layout_panels(const std::vector<mesh::Points>& bodies, const ViewOptions& o, const std::vector<mesh::Colors>& colors,
                                     const std::vector<std::vector<Overlay>>& overlays, double scale) {
  std::vector<BodyPanel> panels;
  for (size_t bi = 0; bi < bodies.size(); ++bi)
    for (View v : o.views) {
      const auto& b = bodies[bi];
      const mesh::Colors* c = bi < colors.size() && colors[bi].rows() == b.rows() ? &colors[bi] : nullptr;
      const Axes a = axes_for(v);
      const Eigen::VectorXd xs = b * a.right;
      const double lo = xs.minCoeff(), hi = xs.maxCoeff();
      const int w = static_cast<int>(std::ceil((hi - lo) * scale)) + 20;
      panels.push_back({&b, c, bi < overlays.size() ? &overlays[bi] : nullptr, v, 0.5 * (lo + hi), w});
    }
  return panels;
}

// Model point -> (pixel x, pixel y, depth towards the viewer) for one panel starting at
// column x0; each body stands on the common floor line.
struct PanelProjection {
  Axes a;
  int x0, width, height;
  double centre, scale, floor_y;
  Eigen::Vector3d operator()(const Eigen::Vector3d& v) const {
    return Eigen::Vector3d(x0 + 0.5 * width + (v.dot(a.right) - centre) * scale, height - 0.05 * height - (v(1) - floor_y) * scale,
                           v.dot(a.toward));
  }
};

// A panel's triangles into the image, z-buffered, Gouraud-shaded (and coloured when the body
// has colours).
class PanelRasterizer {
 public:
  PanelRasterizer(Image& img, std::vector<float>& depth, const mesh::Triangles& triangles, const std::vector<Eigen::Vector3d>& screen,
                  const std::vector<double>& shade, const mesh::Colors* colors, Rgb color)
      : img_(img), depth_(depth), triangles_(triangles), screen_(screen), shade_(shade), colors_(colors), color_(color) {}

  void draw_triangle(Eigen::Index f) {
    const auto& A = vertex(f, 0);
    const auto& B = vertex(f, 1);
    const auto& C = vertex(f, 2);
    const double area = (B(0) - A(0)) * (C(1) - A(1)) - (B(1) - A(1)) * (C(0) - A(0));
    if (std::abs(area) < 1e-12) return;
    const int xmin = std::max(0, static_cast<int>(std::floor(std::min({A(0), B(0), C(0)}))));
    const int xmax = std::min(img_.width() - 1, static_cast<int>(std::ceil(std::max({A(0), B(0), C(0)}))));
    const int ymin = std::max(0, static_cast<int>(std::floor(std::min({A(1), B(1), C(1)}))));
    const int ymax = std::min(img_.height() - 1, static_cast<int>(std::ceil(std::max({A(1), B(1), C(1)}))));
    for (int y = ymin; y <= ymax; ++y)
      for (int x = xmin; x <= xmax; ++x) {
        const double px = x + 0.5, py = y + 0.5;
        const double w0 = ((B(0) - px) * (C(1) - py) - (B(1) - py) * (C(0) - px)) / area;
        const double w1 = ((C(0) - px) * (A(1) - py) - (C(1) - py) * (A(0) - px)) / area;
        const double w2 = 1.0 - w0 - w1;
        if (w0 < 0 || w1 < 0 || w2 < 0) continue;
        const float z = static_cast<float>(w0 * A(2) + w1 * B(2) + w2 * C(2));
        float& zb = depth_[static_cast<size_t>(y) * static_cast<size_t>(img_.width()) + static_cast<size_t>(x)];
        if (z <= zb) continue;
        zb = z;
        img_.at(x, y) = pixel(f, w0, w1, w2);
      }
  }

 private:
  const Eigen::Vector3d& vertex(Eigen::Index f, int k) const { return screen_[static_cast<size_t>(triangles_(f, k))]; }

  // The colour at barycentric (w0, w1, w2) of triangle f.
  Rgb pixel(Eigen::Index f, double w0, double w1, double w2) const {
    const double s = w0 * shade_[static_cast<size_t>(triangles_(f, 0))] + w1 * shade_[static_cast<size_t>(triangles_(f, 1))] +
                     w2 * shade_[static_cast<size_t>(triangles_(f, 2))];
    auto channel = [&](double c) { return static_cast<std::uint8_t>(std::min(255.0, c * s)); };
    if (!colors_) return {channel(color_.r), channel(color_.g), channel(color_.b)};
    // Colours are blended over the triangle like the shading.
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) {
      const double wk = k == 0 ? w0 : k == 1 ? w1 : w2;
      c += wk * colors_->row(triangles_(f, k)).cast<double>().transpose();
    }
    return {channel(c(0)), channel(c(1)), channel(c(2))};
  }

  Image& img_;
  std::vector<float>& depth_;
  const mesh::Triangles& triangles_;
  const std::vector<Eigen::Vector3d>& screen_;
  const std::vector<double>& shade_;
  const mesh::Colors* colors_;
  Rgb color_;
};

// One panel: its vertices projected and shaded, its triangles, then its overlays.
void draw_panel(Image& img, std::vector<float>& depth, const BodyPanel& p, const PanelProjection& to_screen,
                const mesh::Triangles& triangles, Rgb color) {
  const Eigen::Vector3d light = Eigen::Vector3d(0.3, 0.5, 1.0).normalized();
  const mesh::Points& b = *p.body;
  const mesh::Points normals = mesh::vertex_normals(b, triangles);
  const auto n = b.rows();
  const Axes& a = to_screen.a;
  std::vector<Eigen::Vector3d> screen(static_cast<size_t>(n));
  std::vector<double> shade(static_cast<size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    screen[static_cast<size_t>(i)] = to_screen(b.row(i).transpose());
    // Light fixed to the viewer, so every view is lit from the front-top-right.
    const Eigen::Vector3d nv = normals.row(i).transpose();
    const Eigen::Vector3d ns(nv.dot(a.right), nv.dot(a.up), nv.dot(a.toward));
    shade[static_cast<size_t>(i)] = 0.25 + 0.75 * std::max(0.0, ns.dot(light));
  }
  PanelRasterizer raster(img, depth, triangles, screen, shade, p.colors, color);
  for (Eigen::Index f = 0; f < triangles.rows(); ++f) raster.draw_triangle(f);
  if (p.overlays) draw_overlays(img, depth, *p.overlays, to_screen);
}

}  // namespace

Image render_bodies(const std::vector<mesh::Points>& bodies, const mesh::Triangles& triangles, const ViewOptions& o,
                    const std::vector<mesh::Colors>& colors, const std::vector<std::vector<Overlay>>& overlays) {
  check_render_inputs(bodies, triangles, o);
  const double scale = render_scale(bodies, o);
  const std::vector<BodyPanel> panels = layout_panels(bodies, o, colors, overlays, scale);
  int total_width = 0;
  for (const BodyPanel& p : panels) total_width += p.width;
  Image img(std::max(total_width, 1), o.height, o.background);
  std::vector<float> depth(static_cast<size_t>(img.width()) * static_cast<size_t>(img.height()),
                           -std::numeric_limits<float>::infinity());
  int x0 = 0;
  for (const BodyPanel& p : panels) {
    const double floor_y = p.body->col(1).minCoeff();
    const PanelProjection to_screen{axes_for(p.view), x0, p.width, o.height, p.centre, scale, floor_y};
    draw_panel(img, depth, p, to_screen, triangles, o.color);
    x0 += p.width;
  }
  return img;
}

Image render_grid(const std::vector<mesh::Points>& bodies, const mesh::Triangles& triangles, int columns, const ViewOptions& options,
                  const std::vector<mesh::Colors>& colors) {
  if (columns <= 0 || columns >= static_cast<int>(bodies.size())) return render_bodies(bodies, triangles, options, colors);
  // One scale for every row: the tallest body of all sets it.
  ViewOptions o = options;
  if (o.scale_height_m <= 0)
    for (const auto& b : bodies) o.scale_height_m = std::max(o.scale_height_m, mesh::bounding_box(b).extent()(1));
  std::vector<Image> rows;
  for (std::size_t first = 0; first < bodies.size(); first += static_cast<std::size_t>(columns)) {
    const std::size_t last = std::min(bodies.size(), first + static_cast<std::size_t>(columns));
    std::vector<mesh::Points> row(bodies.begin() + static_cast<long>(first), bodies.begin() + static_cast<long>(last));
    std::vector<mesh::Colors> row_colors;
    if (!colors.empty()) row_colors.assign(colors.begin() + static_cast<long>(first), colors.begin() + static_cast<long>(last));
    rows.push_back(render_bodies(row, triangles, o, row_colors));
  }
  int width = 0, height = 0;
  for (const auto& r : rows) width = std::max(width, r.width()), height += r.height();
  Image out(width, height, options.background);
  int y0 = 0;
  for (const auto& r : rows) {
    for (int y = 0; y < r.height(); ++y)
      for (int x = 0; x < r.width(); ++x) out.at(x, y0 + y) = r.at(x, y);
    y0 += r.height();
  }
  return out;
}

}  // namespace bodyspace::render
