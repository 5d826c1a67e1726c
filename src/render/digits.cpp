#include "render/digits.h"

namespace bodyspace::render {
namespace {
// Each row 3 bits, most significant bit left.
int glyph_row(char c, int row) {
  static const int digits[10][5] = {{7, 5, 5, 5, 7}, {2, 6, 2, 2, 7}, {7, 1, 7, 4, 7}, {7, 1, 7, 1, 7}, {5, 5, 7, 1, 1},
                                    {7, 4, 7, 1, 7}, {7, 4, 7, 5, 7}, {7, 1, 1, 1, 1}, {7, 5, 7, 5, 7}, {7, 5, 7, 1, 7}};
  if (c >= '0' && c <= '9') return digits[c - '0'][row];
  if (c == '.') return row == 4 ? 2 : 0;
  if (c == '-') return row == 2 ? 7 : 0;
  return 0;
}
}  // namespace

void draw_digits(Image& img, int x, int y, const std::string& s, int scale, Rgb color) {
  for (size_t i = 0; i < s.size(); ++i)
    for (int r = 0; r < 5; ++r)
      for (int c = 0; c < 3; ++c)
        if (glyph_row(s[i], r) & (4 >> c))
          for (int dy = 0; dy < scale; ++dy)
            for (int dx = 0; dx < scale; ++dx) {
              const int px = x + static_cast<int>(i) * 4 * scale + c * scale + dx, py = y + r * scale + dy;
              if (px >= 0 && py >= 0 && px < img.width() && py < img.height()) img.at(px, py) = color;
            }
}

}  // namespace bodyspace::render
