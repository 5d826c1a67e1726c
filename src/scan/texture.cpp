#include "scan/texture.h"

#include <algorithm>
#include <cmath>

namespace bodyspace::scan {

ScanTexture ScanTexture::checkerboard(int squares) {
  ScanTexture t;
  t.squares_ = std::max(1, squares);
  return t;
}

ScanTexture ScanTexture::from_png(const std::filesystem::path& path) {
  ScanTexture t;
  t.image_ = read_png(path);
  return t;
}

Rgb ScanTexture::sample(double u, double v) const {
  u -= std::floor(u);
  v -= std::floor(v);
  if (!image_) {
    const int a = std::min(squares_ - 1, static_cast<int>(u * squares_));
    const int b = std::min(squares_ - 1, static_cast<int>(v * squares_));
    return (a + b) % 2 ? Rgb{230, 230, 230} : Rgb{40, 60, 160};
  }
  const Image& img = *image_;
  // Image rows run top-down; v runs bottom-up.
  const int x = std::clamp(static_cast<int>(u * img.width()), 0, img.width() - 1);
  const int y = std::clamp(static_cast<int>((1.0 - v) * img.height()), 0, img.height() - 1);
  return img.at(x, y);
}

}  // namespace bodyspace::scan
