// libFuzzer target for BVH poses: a pose or a bodyspace::Error naming the line.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "common/errors.h"
#include "transfer/pose.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)bodyspace::transfer::parse_bvh(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.bvh");
  } catch (const bodyspace::Error&) {
  }
  return 0;
}
