// libFuzzer target for the fit blob decoder (header + Draco buffer): any bytes decode to a
// body of the template's vertex count or give a bodyspace::Error, never a crash.
// Seeds: fuzz/tools/make_body_codec_seeds.cpp writes valid blobs of the same grid.
//
// The header holds a checksum of the Draco buffer, so nearly every mutation stops at the
// checksum test. Each input is therefore decoded twice: as it is, and with the checksum
// recomputed, which takes the mutated buffer on into Draco and the prediction traversal.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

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
    const std::uint32_t sum = fnv1a32(fixed.data() + kHeaderSize, fixed.size() - kHeaderSize);
    std::memcpy(fixed.data() + kChecksumOffset, &sum, sizeof sum);
    decode(fixed);
  }
  return 0;
}
