// How fast a large binary PLY is read: a 1M-vertex, 2M-triangle scan-sized mesh with
// normals and confidence, written once to a temporary file and read several times.
// Prints the best and median wall time; the target is under 1 s.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "common/file_util.h"
#include "mesh/ply_io.h"

using namespace bodyspace;

int main(int argc, char** argv) {
  const int side = argc > 1 ? std::atoi(argv[1]) : 1000;  // side x side grid = 1M vertices
  mesh::Mesh m;
  m.positions.resize(side * side, 3);
  m.normals.resize(side * side, 3);
  m.confidence.resize(side * side);
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j) {
      const int v = i * side + j;
      m.positions.row(v) << i * 0.002, j * 0.002, 0.01 * std::sin(i * 0.01) * std::cos(j * 0.013);
      m.normals.row(v) << 0, 0, 1;
      m.confidence(v) = static_cast<float>((i + j) % 100) / 100.0f;
    }
  m.triangles.resize(2 * (side - 1) * (side - 1), 3);
  int f = 0;
  for (int i = 0; i + 1 < side; ++i)
    for (int j = 0; j + 1 < side; ++j) {
      const int a = i * side + j, b = a + 1, c = a + side, d = c + 1;
      m.triangles.row(f++) << a, c, b;
      m.triangles.row(f++) << b, c, d;
    }
  const auto path = std::filesystem::temp_directory_path() / "bodyspace-bench-1m.ply";
  mesh::write_ply(m, path);
  const auto bytes = std::filesystem::file_size(path);

  std::vector<double> times;
  for (int run = 0; run < 5; ++run) {
    const auto t0 = std::chrono::steady_clock::now();
    const mesh::Mesh back = mesh::read_ply(path);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    times.push_back(s);
    if (back.vertex_count() != m.vertex_count()) return 1;
  }
  // The parse alone, from memory, separates disk from decoding.
  const std::string data = read_file(path);
  const auto t0 = std::chrono::steady_clock::now();
  const mesh::Mesh parsed = mesh::parse_ply(data, "memory");
  const double parse_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::filesystem::remove(path);
  std::sort(times.begin(), times.end());
  std::printf("binary PLY read: %d vertices, %d triangles, %.1f MB (xyz, normals, quality as float)\n", parsed.vertex_count(),
              parsed.triangle_count(), static_cast<double>(bytes) / 1e6);
  std::printf("  read_ply  best %.3f s  median %.3f s  (%.0f MB/s)\n", times.front(), times[times.size() / 2],
              static_cast<double>(bytes) / 1e6 / times.front());
  std::printf("  parse_ply from memory %.3f s\n", parse_s);
  return 0;
}
