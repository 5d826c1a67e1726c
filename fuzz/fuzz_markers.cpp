// libFuzzer target for marker CSV files (name,x,y,z): markers or a bodyspace::Error.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "common/errors.h"
#include "scan/markers.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)bodyspace::scan::parse_markers(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.csv");
  } catch (const bodyspace::Error&) {
  }
  return 0;
}
