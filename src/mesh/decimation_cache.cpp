#include "mesh/decimation_cache.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>

#include "common/errors.h"
#include "common/file_util.h"
#include "common/hash.h"

namespace bodyspace::mesh {
namespace {

// The entry's layout (native byte order: the cache is this machine's): the magic, the fine
// vertex count, the coarse vertex and triangle counts, then coarse_to_fine, the coarse
// triangles, each fine vertex's coarse triangle and barycentric weights, and last the FNV-1a
// hash of all that (a flipped bit in a weight passes every range check, and moved 11,594 of
// a fit's vertices by up to 2.7 mm: found by a hostile probe).
constexpr std::string_view kDecimationMagic = "bodyspace decimation 2\n";
constexpr size_t kDecimationHashBytes = 16;  // fnv1a64_hex

template <class T>
void put(std::string& out, const T& value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof value);
}

std::string encode_decimation(const DecimationResult& r, int fine) {
  std::string out(kDecimationMagic);
  put(out, static_cast<std::int32_t>(fine));
  put(out, static_cast<std::int32_t>(r.coarse_to_fine.size()));
  put(out, static_cast<std::int32_t>(r.triangles.rows()));
  for (int v : r.coarse_to_fine) put(out, static_cast<std::int32_t>(v));
  for (Eigen::Index t = 0; t < r.triangles.rows(); ++t)
    for (int k = 0; k < 3; ++k) put(out, static_cast<std::int32_t>(r.triangles(t, k)));
  for (const SurfacePoint& p : r.fine_to_coarse) {
    put(out, static_cast<std::int32_t>(p.triangle));
    for (int k = 0; k < 3; ++k) put(out, p.barycentric(k));
  }
  return out + fnv1a64_hex(out);
}

// The largest entry a mesh of `fine` vertices can have (coarse <= fine, its triangles at most
// 3 fine): what is bigger is not read (a huge file or a link to one was read whole before).
std::uintmax_t largest_entry(Eigen::Index fine) {
  const auto n = static_cast<std::uintmax_t>(fine);
  return kDecimationMagic.size() + 12 + 4 * n + 36 * n + 28 * n + kDecimationHashBytes;
}

// Reads sizeof(T) bytes at `at`, or fails once past the end.
class Reader {
 public:
  explicit Reader(std::string_view bytes) : bytes_(bytes) {}
  template <class T>
  bool get(T& value) {
    if (bytes_.size() - at_ < sizeof value) return false;
    std::memcpy(&value, bytes_.data() + at_, sizeof value);
    at_ += sizeof value;
    return true;
  }
  bool skip(std::string_view expected) {
    if (bytes_.substr(0, expected.size()) != expected) return false;
    at_ = expected.size();
    return true;
  }
  bool at_end() const { return at_ == bytes_.size(); }

 private:
  std::string_view bytes_;
  size_t at_ = 0;
};

// The entry as decimate() made it, or nothing when it is not whole or not of this mesh.
std::optional<DecimationResult> decode_decimation(std::string_view whole, const Points& positions) {
  if (whole.size() < kDecimationHashBytes) return std::nullopt;
  const std::string_view bytes = whole.substr(0, whole.size() - kDecimationHashBytes);
  if (fnv1a64_hex(bytes) != whole.substr(bytes.size())) return std::nullopt;
  Reader in(bytes);
  std::int32_t fine = 0, coarse = 0, triangles = 0;
  if (!in.skip(kDecimationMagic) || !in.get(fine) || !in.get(coarse) || !in.get(triangles)) return std::nullopt;
  if (fine != positions.rows() || coarse < 0 || coarse > fine || triangles < 0) return std::nullopt;
  DecimationResult r;
  r.coarse_to_fine.resize(static_cast<size_t>(coarse));
  for (int& v : r.coarse_to_fine) {
    std::int32_t x = 0;
    if (!in.get(x) || x < 0 || x >= fine) return std::nullopt;
    v = x;
  }
  r.triangles.resize(triangles, 3);
  for (Eigen::Index t = 0; t < triangles; ++t)
    for (int k = 0; k < 3; ++k) {
      std::int32_t x = 0;
      if (!in.get(x) || x < 0 || x >= coarse) return std::nullopt;
      r.triangles(t, k) = x;
    }
  r.fine_to_coarse.resize(static_cast<size_t>(fine));
  for (SurfacePoint& p : r.fine_to_coarse) {
    std::int32_t t = 0;
    if (!in.get(t) || t < -1 || t >= triangles) return std::nullopt;
    p.triangle = t;
    for (int k = 0; k < 3; ++k)
      if (!in.get(p.barycentric(k)) || !std::isfinite(p.barycentric(k))) return std::nullopt;
  }
  if (!in.at_end()) return std::nullopt;
  r.positions.resize(coarse, 3);
  for (Eigen::Index c = 0; c < coarse; ++c) r.positions.row(c) = positions.row(r.coarse_to_fine[static_cast<size_t>(c)]);
  return r;
}
}  // namespace

std::filesystem::path decimation_cache_entry(const Points& positions, const Triangles& triangles, int target_vertices,
                                             const std::filesystem::path& folder) {
  // Both are row-major (mesh.h): their bytes are the mesh.
  std::string key(kDecimationMagic);
  key += std::to_string(target_vertices) + "\n";
  key.append(reinterpret_cast<const char*>(positions.data()), static_cast<size_t>(positions.size()) * sizeof(double));
  key.append(reinterpret_cast<const char*>(triangles.data()), static_cast<size_t>(triangles.size()) * sizeof(int));
  return folder / ("decimation-" + fnv1a64_hex(key) + ".bin");
}

DecimationResult cached_decimate(const Points& positions, const Triangles& triangles, int target_vertices,
                                 const std::filesystem::path& folder) {
  if (folder.empty()) return decimate(positions, triangles, target_vertices);
  const std::filesystem::path entry = decimation_cache_entry(positions, triangles, target_vertices, folder);
  std::error_code ec;
  if (std::filesystem::is_regular_file(entry, ec) && std::filesystem::file_size(entry, ec) <= largest_entry(positions.rows()) && !ec) {
    try {
      if (std::optional<DecimationResult> kept = decode_decimation(read_file(entry), positions)) return std::move(*kept);
    } catch (const Error&) {
      // unreadable: made again below
    }
  }
  DecimationResult made = decimate(positions, triangles, target_vertices);
  try {
    std::filesystem::create_directories(folder, ec);
    write_file_atomic(entry, encode_decimation(made, static_cast<int>(positions.rows())));
  } catch (const Error&) {
    // a folder that cannot be written: the next run decimates again
  }
  return made;
}

}  // namespace bodyspace::mesh
