// libFuzzer target for the fit blob decoder (header + Draco buffer): any bytes decode to a
// body of the template's vertex count or give a bodyspace::Error, never a crash.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "common/errors.h"
#include "store/body_codec.h"

namespace {
// A small template: a 12 x 12 grid of vertices in two triangles a cell.
const bodyspace::store::BodyCodec& codec() {
  static const bodyspace::store::BodyCodec c = [] {
    const int n = 12;
    bodyspace::mesh::Points p(n * n, 3);
    bodyspace::mesh::Triangles t(2 * (n - 1) * (n - 1), 3);
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) p.row(y * n + x) << 0.01 * x, 0.01 * y, 0;
    int f = 0;
    for (int y = 0; y + 1 < n; ++y)
      for (int x = 0; x + 1 < n; ++x) {
        const int a = y * n + x;
        t.row(f++) << a, a + 1, a + n;
        t.row(f++) << a + 1, a + n + 1, a + n;
      }
    return bodyspace::store::BodyCodec(p, t);
  }();
  return c;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    bodyspace::mesh::Points out;
    codec().decode(std::string_view(reinterpret_cast<const char*>(data), size), out, "fuzz blob");
  } catch (const bodyspace::Error&) {
  }
  return 0;
}
