#include "transfer/texture_transfer.h"

#include <algorithm>
#include <cmath>

#include "common/errors.h"
#include "scan/texture.h"
#include "spatial/triangle_bvh.h"

namespace bodyspace::transfer {

std::size_t VertexColors::seen_count() const { return static_cast<std::size_t>(std::count(seen.begin(), seen.end(), 1)); }

VertexColors transfer_scan_colors(const mesh::Points& fitted, const mesh::Triangles& triangles, const mesh::Mesh& scan, double max_distance_m) {
  if (!scan.has_colors()) throw_input("the scan has no colours to transfer");
  if (scan.triangles.rows() == 0) throw_input("the scan has no triangles");
  const spatial::TriangleBvh bvh(scan.positions, scan.triangles);
  const auto n = fitted.rows();
  VertexColors out;
  out.colors.setZero(n, 3);
  out.seen.assign(static_cast<std::size_t>(n), 0);
  for (Eigen::Index v = 0; v < n; ++v) {
    const spatial::ClosestPoint cp = bvh.closest_point(fitted.row(v).transpose(), max_distance_m);
    if (!cp.found() || cp.on_boundary) continue;
    // The nearest corner's colour, not a blend: a scan's colours are already an average
    // over its fused samples, and blending once more smears every edge of the pattern.
    int corner = 0;
    cp.barycentric.maxCoeff(&corner);
    out.colors.row(v) = scan.colors.row(scan.triangles(cp.triangle, corner));
    out.seen[static_cast<std::size_t>(v)] = 1;
  }
  // Holes take the colour of the seen skin around them: rings of neighbours, outwards.
  std::vector<std::vector<int>> neighbours(static_cast<std::size_t>(n));
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = triangles(t, k), b = triangles(t, (k + 1) % 3);
      neighbours[static_cast<std::size_t>(a)].push_back(b);
      neighbours[static_cast<std::size_t>(b)].push_back(a);
    }
  std::vector<char> known = out.seen;
  for (bool changed = true; changed;) {
    changed = false;
    std::vector<char> next = known;
    for (Eigen::Index v = 0; v < n; ++v) {
      if (known[static_cast<std::size_t>(v)]) continue;
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      int count = 0;
      for (int u : neighbours[static_cast<std::size_t>(v)])
        if (known[static_cast<std::size_t>(u)]) sum += out.colors.row(u).cast<double>().transpose(), ++count;
      if (!count) continue;
      for (int k = 0; k < 3; ++k) out.colors(v, k) = static_cast<std::uint8_t>(std::lround(sum(k) / count));
      next[static_cast<std::size_t>(v)] = 1;
      changed = true;
    }
    known.swap(next);
  }
  return out;
}

Image bake_texture(const mesh::Colors& colors, const mesh::Triangles& triangles, const mesh::Uvs& texcoords,
                   const mesh::Triangles& corner_texcoords, int size) {
  if (size < 16 || size > 8192) throw_usage("a texture is 16 to 8192 pixels a side, not " + std::to_string(size));
  if (corner_texcoords.rows() != triangles.rows()) throw_usage("bake_texture: UV corners and triangles differ in count");
  if (colors.rows() <= triangles.maxCoeff()) throw_usage("bake_texture: fewer colours than vertices");
  Image img(size, size, {0, 0, 0});
  std::vector<char> filled(static_cast<std::size_t>(size) * static_cast<std::size_t>(size), 0);
  for (Eigen::Index t = 0; t < triangles.rows(); ++t) {
    Eigen::Vector2d p[3];
    Eigen::Vector3d c[3];
    for (int k = 0; k < 3; ++k) {
      const auto uv = texcoords.row(corner_texcoords(t, k));
      p[k] = Eigen::Vector2d(uv(0) * size, (1.0 - uv(1)) * size);  // image rows run down, v up
      c[k] = colors.row(triangles(t, k)).cast<double>().transpose();
    }
    const double area = (p[1] - p[0]).x() * (p[2] - p[0]).y() - (p[1] - p[0]).y() * (p[2] - p[0]).x();
    if (std::abs(area) < 1e-12) continue;
    const int x0 = std::max(0, static_cast<int>(std::floor(std::min({p[0].x(), p[1].x(), p[2].x()}))));
    const int x1 = std::min(size - 1, static_cast<int>(std::ceil(std::max({p[0].x(), p[1].x(), p[2].x()}))));
    const int y0 = std::max(0, static_cast<int>(std::floor(std::min({p[0].y(), p[1].y(), p[2].y()}))));
    const int y1 = std::min(size - 1, static_cast<int>(std::ceil(std::max({p[0].y(), p[1].y(), p[2].y()}))));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const Eigen::Vector2d q(x + 0.5, y + 0.5);
        auto edge = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return (b - a).x() * (q - a).y() - (b - a).y() * (q - a).x(); };
        const double w0 = edge(p[1], p[2]) / area, w1 = edge(p[2], p[0]) / area, w2 = edge(p[0], p[1]) / area;
        if (w0 < -1e-9 || w1 < -1e-9 || w2 < -1e-9) continue;
        const Eigen::Vector3d col = w0 * c[0] + w1 * c[1] + w2 * c[2];
        img.at(x, y) = {static_cast<std::uint8_t>(std::clamp(std::lround(col(0)), 0L, 255L)),
                        static_cast<std::uint8_t>(std::clamp(std::lround(col(1)), 0L, 255L)),
                        static_cast<std::uint8_t>(std::clamp(std::lround(col(2)), 0L, 255L))};
        filled[static_cast<std::size_t>(y) * static_cast<std::size_t>(size) + static_cast<std::size_t>(x)] = 1;
      }
  }
  // Grow the islands by a few pixels (the gutter), so that bilinear filtering and mipmaps do
  // not pull the black background across seams.
  for (int pass = 0; pass < 4; ++pass) {
    std::vector<char> next = filled;
    Image grown = img;
    for (int y = 0; y < size; ++y)
      for (int x = 0; x < size; ++x) {
        if (filled[static_cast<std::size_t>(y) * static_cast<std::size_t>(size) + static_cast<std::size_t>(x)]) continue;
        int sum[3] = {0, 0, 0}, count = 0;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int xx = x + dx, yy = y + dy;
            if (xx < 0 || yy < 0 || xx >= size || yy >= size) continue;
            if (!filled[static_cast<std::size_t>(yy) * static_cast<std::size_t>(size) + static_cast<std::size_t>(xx)]) continue;
            const Rgb& c = img.at(xx, yy);
            sum[0] += c.r, sum[1] += c.g, sum[2] += c.b, ++count;
          }
        if (!count) continue;
        grown.at(x, y) = {static_cast<std::uint8_t>(sum[0] / count), static_cast<std::uint8_t>(sum[1] / count), static_cast<std::uint8_t>(sum[2] / count)};
        next[static_cast<std::size_t>(y) * static_cast<std::size_t>(size) + static_cast<std::size_t>(x)] = 1;
      }
    img = grown;
    filled.swap(next);
  }
  return img;
}

double checker_score(const VertexColors& c, const mesh::Uvs& vertex_uvs, int squares, const std::vector<int>& skip) {
  const scan::ScanTexture checker = scan::ScanTexture::checkerboard(squares);
  std::vector<char> skipped(static_cast<std::size_t>(c.colors.rows()), 0);
  for (int v : skip)
    if (v >= 0 && v < c.colors.rows()) skipped[static_cast<std::size_t>(v)] = 1;
  // The two colours of the board, to tell which square a transferred colour is from.
  const Rgb a = checker.sample(0.5 / squares, 0.5 / squares), b = checker.sample(1.5 / squares, 0.5 / squares);
  auto d2 = [](const Rgb& x, const Eigen::Matrix<std::uint8_t, 1, 3>& y) {
    const double r = x.r - y(0), g = x.g - y(1), bl = x.b - y(2);
    return r * r + g * g + bl * bl;
  };
  std::size_t right = 0, total = 0;
  for (Eigen::Index v = 0; v < c.colors.rows(); ++v) {
    if (!c.seen[static_cast<std::size_t>(v)] || skipped[static_cast<std::size_t>(v)]) continue;
    const Rgb truth = checker.sample(vertex_uvs(v, 0), vertex_uvs(v, 1));
    const bool nearer_a = d2(a, c.colors.row(v)) < d2(b, c.colors.row(v));
    const bool truth_a = truth.r == a.r && truth.g == a.g && truth.b == a.b;
    right += nearer_a == truth_a;
    ++total;
  }
  return total ? static_cast<double>(right) / static_cast<double>(total) : 0;
}

}  // namespace bodyspace::transfer
