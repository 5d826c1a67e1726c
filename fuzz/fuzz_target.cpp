// libFuzzer target for the MakeHuman .target parser.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "body/target.h"
#include "common/errors.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    bodyspace::body::parse_target(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.target", 19158);
  } catch (const bodyspace::Error&) {
  }
  return 0;
}
