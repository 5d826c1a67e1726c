// libFuzzer target for the PLY reader: any bytes must give a mesh or a bodyspace::Error,
// never a crash, a hang or an unbounded allocation.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "common/errors.h"
#include "mesh/ply_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto m = bodyspace::mesh::parse_ply(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.ply");
    m.validate("fuzz.ply");
  } catch (const bodyspace::Error&) {
  }
  return 0;
}
