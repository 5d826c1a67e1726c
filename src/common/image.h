// An 8-bit RGB image with PNG input and output (libpng).
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace bodyspace {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
};

class Image {
 public:
  Image(int width, int height, Rgb fill = {255, 255, 255});
  int width() const { return width_; }
  int height() const { return height_; }
  Rgb& at(int x, int y) { return pixels_[static_cast<size_t>(y) * static_cast<size_t>(width_) + static_cast<size_t>(x)]; }
  const Rgb& at(int x, int y) const { return pixels_[static_cast<size_t>(y) * static_cast<size_t>(width_) + static_cast<size_t>(x)]; }
  const std::vector<Rgb>& pixels() const { return pixels_; }
  Rgb* data() { return pixels_.data(); }

 private:
  int width_, height_;
  std::vector<Rgb> pixels_;
};

/// Reads a PNG (any bit depth or colour type; alpha is dropped, grey becomes RGB).
/// \throw Error(input) naming the file when it is missing, not a PNG, or corrupt.
Image read_png(const std::filesystem::path& path);

/// Writes `image` as an 8-bit RGB PNG, atomically.
/// \throw Error(input) naming the file when it cannot be written.
void write_png(const Image& image, const std::filesystem::path& path);
/// The PNG file's bytes; `what` names it in errors.
std::string encode_png(const Image& image, const std::string& what);

}  // namespace bodyspace
