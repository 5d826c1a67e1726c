// libFuzzer target for import manifests: rows (each with its own error, if any) or a
// bodyspace::Error for the file as a whole.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "common/errors.h"
#include "store/manifest.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)bodyspace::store::parse_manifest(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz/manifest.csv");
  } catch (const bodyspace::Error&) {
  }
  return 0;
}
