#include "query/mesh_value.h"

#include <cstring>

#include "common/errors.h"

namespace bodyspace::query {
namespace {
constexpr char kMagic[4] = {'B', 'S', 'M', 'V'};
constexpr std::uint8_t kVersion = 1;
}  // namespace

bool is_mesh_value(std::string_view bytes) {
  return bytes.size() >= kMeshHeaderBytes && std::memcmp(bytes.data(), kMagic, 4) == 0;
}

MeshHeader read_mesh_header(std::string_view bytes, const std::string& what) {
  if (!is_mesh_value(bytes)) throw_usage(what + " is not a mesh");
  if (static_cast<std::uint8_t>(bytes[4]) != kVersion) throw_usage(what + " is a mesh of an unknown version");
  MeshHeader h;
  const auto enc = static_cast<std::uint8_t>(bytes[5]);
  if (enc != 1 && enc != 2) throw_usage(what + " is a mesh of an unknown encoding");
  h.encoding = static_cast<MeshEncoding>(enc);
  std::memcpy(&h.template_id, bytes.data() + 8, 8);
  std::memcpy(&h.vertex_count, bytes.data() + 16, 4);
  if (h.encoding == MeshEncoding::positions && bytes.size() != positions_value_bytes(h.vertex_count))
    throw_usage(what + " is a truncated mesh");
  return h;
}

void write_mesh_header(const MeshHeader& h, char* out) {
  std::memset(out, 0, kMeshHeaderBytes);
  std::memcpy(out, kMagic, 4);
  out[4] = static_cast<char>(kVersion);
  out[5] = static_cast<char>(h.encoding);
  std::memcpy(out + 8, &h.template_id, 8);
  std::memcpy(out + 16, &h.vertex_count, 4);
}

void write_positions_value(std::int64_t template_id, const double* xyz, std::size_t vertex_count, char* out) {
  write_mesh_header({MeshEncoding::positions, template_id, static_cast<std::uint32_t>(vertex_count)}, out);
  std::memcpy(out + kMeshHeaderBytes, xyz, 24 * vertex_count);
}

}  // namespace bodyspace::query
