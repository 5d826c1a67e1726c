// The small template the fit-blob fuzz target and its seed generator share: a 12 x 12 grid
// of vertices, two triangles a cell. Both must use the same one, or the seeds would not
// decode and the fuzzer would stay at the header check.
#pragma once
#include "store/body_codec.h"

namespace bodyspace::fuzz {

inline const store::BodyCodec& grid_codec() {
  static const store::BodyCodec codec = [] {
    const int n = 12;
    mesh::Points p(n * n, 3);
    mesh::Triangles t(2 * (n - 1) * (n - 1), 3);
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) p.row(y * n + x) << 0.01 * x, 0.01 * y, 0;
    int f = 0;
    for (int y = 0; y + 1 < n; ++y)
      for (int x = 0; x + 1 < n; ++x) {
        const int a = y * n + x;
        t.row(f++) << a, a + 1, a + n;
        t.row(f++) << a + 1, a + n + 1, a + n;
      }
    return store::BodyCodec(p, t);
  }();
  return codec;
}

}  // namespace bodyspace::fuzz
