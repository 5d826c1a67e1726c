// libFuzzer target for the OBJ reader (and group selection on what it reads).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "common/errors.h"
#include "mesh/obj_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const auto obj = bodyspace::mesh::parse_obj(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.obj");
    obj.mesh.validate("fuzz.obj");
    for (const auto& g : obj.group_names) bodyspace::mesh::select_group(obj, g);
  } catch (const bodyspace::Error&) {
  }
  return 0;
}
