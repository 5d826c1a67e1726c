// Numbers drawn into pictures with a built-in 3x5 pixel font (digits, '.', '-'), so that
// plots and colour bars need no font library.
#pragma once
#include <string>

#include "common/image.h"

namespace bodyspace::render {

/// Draws `s` with its top-left at (x, y), each font pixel `scale` pixels wide; other
/// characters are blank. Pixels outside the image are skipped.
void draw_digits(Image& img, int x, int y, const std::string& s, int scale, Rgb color);

}  // namespace bodyspace::render
