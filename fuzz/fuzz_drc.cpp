// libFuzzer target for the Draco mesh reader (.drc files: `export --format drc`, `convert`):
// any bytes must give a mesh or a bodyspace::Error, never a crash, a hang or an unbounded
// allocation, inside Draco's decoder included.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "common/errors.h"
#include "mesh/draco_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto m = bodyspace::mesh::parse_drc(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.drc");
    m.validate("fuzz.drc");
  } catch (const bodyspace::Error&) {
  }
  return 0;
}
