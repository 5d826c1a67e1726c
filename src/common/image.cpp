#include "common/image.h"

#include <cstring>

#include <png.h>

#include "common/errors.h"
#include "common/file_util.h"

namespace bodyspace {

Image::Image(int width, int height, Rgb fill) : width_(width), height_(height) {
  if (width < 1 || height < 1 || width > 16384 || height > 16384)
    throw_usage("image size must be 1..16384 pixels a side, got " + std::to_string(width) + "x" + std::to_string(height));
  pixels_.assign(static_cast<size_t>(width) * static_cast<size_t>(height), fill);
}

Image read_png(const std::filesystem::path& path) {
  const std::string bytes = read_file(path);
  if (bytes.size() < 8 || png_sig_cmp(reinterpret_cast<png_const_bytep>(bytes.data()), 0, 8) != 0)
    throw_input(path.string() + ": not a PNG file");
  png_image img;
  std::memset(&img, 0, sizeof(img));
  img.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&img, bytes.data(), bytes.size()))
    throw_input(path.string() + ": unreadable PNG: " + img.message);
  img.format = PNG_FORMAT_RGB;
  if (img.width < 1 || img.height < 1 || img.width > 16384 || img.height > 16384) {
    png_image_free(&img);
    throw_input(path.string() + ": PNG size " + std::to_string(img.width) + "x" + std::to_string(img.height) +
                " is outside 1..16384 a side");
  }
  Image out(static_cast<int>(img.width), static_cast<int>(img.height));
  static_assert(sizeof(Rgb) == 3, "Rgb must be three packed bytes");
  if (!png_image_finish_read(&img, nullptr, out.data(), 0, nullptr)) {
    const std::string why = img.message;
    png_image_free(&img);
    throw_input(path.string() + ": corrupt PNG: " + why);
  }
  return out;
}

void write_png(const Image& image, const std::filesystem::path& path) { write_file_atomic(path, encode_png(image, path.string())); }

std::string encode_png(const Image& image, const std::string& what) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) throw_internal("libpng could not start");
  std::string bytes;
  // libpng reports errors by longjmp; nothing with a destructor lives between here and
  // the writes below except `bytes`, which outlives the jump target.
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw_input(what + ": PNG encoding failed");
  }
  png_set_write_fn(
      png, &bytes,
      [](png_structp p, png_bytep data, png_size_t n) {
        static_cast<std::string*>(png_get_io_ptr(p))->append(reinterpret_cast<const char*>(data), n);
      },
      nullptr);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width()), static_cast<png_uint_32>(image.height()), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < image.height(); ++y)
    png_write_row(png, reinterpret_cast<png_const_bytep>(&image.at(0, y)));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return bytes;
}

}  // namespace bodyspace
