// The texture a virtual scan's colours come from, in the template's UV space: a
// checkerboard by default (so that texture transfer can be scored) or any PNG.
#pragma once
#include <filesystem>
#include <optional>

#include "common/image.h"

namespace bodyspace::scan {

class ScanTexture {
 public:
  /// An n x n checkerboard of two colours (n = 8 by default).
  static ScanTexture checkerboard(int squares = 8);
  /// A PNG image. \throw Error(input) naming the file when it cannot be read.
  static ScanTexture from_png(const std::filesystem::path& path);

  /// The colour at (u, v) in [0,1]^2 (v up, as OBJ has it); outside, coordinates wrap.
  Rgb sample(double u, double v) const;

 private:
  int squares_ = 8;
  std::optional<Image> image_;
};

}  // namespace bodyspace::scan
