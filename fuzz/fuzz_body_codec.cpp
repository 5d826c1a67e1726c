// libFuzzer target for the fit blob decoder (header + Draco buffer): any bytes decode to a
// body of the template's vertex count or give a bodyspace::Error, never a crash.
// Seeds: fuzz/tools/make_body_codec_seeds.cpp writes valid blobs of the same grid.
//
// The header holds a checksum of the Draco bytes, so nearly every mutation stops at the
// checksum test. Each input is therefore decoded twice: as it is, and with the checksum
// recomputed (CRC-32 for the BSD2 layout, FNV-1a for BSD1, by the magic), which takes the
// mutated bytes on into Draco and the prediction traversal. Seeds of both layouts.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include <zlib.h>

#include "common/errors.h"
#include "grid_codec.h"

namespace {
constexpr std::size_t kHeaderSize = 32, kChecksumOffset = 28;  // store/body_codec.cpp's Header

std::uint32_t fnv1a32(const char* data, std::size_t size) {
  std::uint32_t h = 2166136261u;
  for (std::size_t i = 0; i < size; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 16777619u;
  }
  return h;
}

void decode(std::string_view bytes) {
  try {
    bodyspace::mesh::Points out;
    bodyspace::fuzz::grid_codec().decode(bytes, out, "fuzz blob");
  } catch (const bodyspace::Error&) {
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  decode(bytes);
  if (size >= kHeaderSize) {
    std::string fixed(bytes);
    const char* rest = fixed.data() + kHeaderSize;
    const std::size_t rest_size = fixed.size() - kHeaderSize;
    const std::uint32_t sum = fixed.compare(0, 4, "BSD1") == 0
                                  ? fnv1a32(rest, rest_size)
                                  : static_cast<std::uint32_t>(crc32(0L, reinterpret_cast<const Bytef*>(rest), static_cast<uInt>(rest_size)));
    std::memcpy(fixed.data() + kChecksumOffset, &sum, sizeof sum);
    decode(fixed);
  }
  return 0;
}
