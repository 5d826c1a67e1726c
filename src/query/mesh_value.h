// The `mesh` value of the query language: a body in template topology as one SQLite BLOB,
// so that bodies flow between functions, subqueries and aggregates like any other value.
//
// Layout (little-endian): "BSMV", version 1, encoding, 2 zero bytes, the template id
// (int64), the vertex count (uint32), 4 zero bytes, then the payload:
//  - encoding 1: the positions, float64, x y z per vertex (what functions make);
//  - encoding 2: a stored fit's body-codec bytes (what the `bodies` view's `mesh` column
//    gives: the blob as stored, decoded only when a function needs the positions).
#pragma once
#include <cstdint>
#include <string>
#include <string_view>

#include "mesh/mesh.h"

namespace bodyspace::query {

constexpr std::size_t kMeshHeaderBytes = 24;

enum class MeshEncoding : std::uint8_t { positions = 1, stored_fit = 2 };

struct MeshHeader {
  MeshEncoding encoding = MeshEncoding::positions;
  std::int64_t template_id = 0;
  std::uint32_t vertex_count = 0;
};

/// Whether the bytes start like a mesh value.
bool is_mesh_value(std::string_view bytes);
/// \throw Error(usage) naming `what` when the bytes are not a well-formed mesh value.
MeshHeader read_mesh_header(std::string_view bytes, const std::string& what);
/// The payload after the header.
inline std::string_view mesh_payload(std::string_view bytes) { return bytes.substr(kMeshHeaderBytes); }

/// Writes a header into `out` (kMeshHeaderBytes bytes).
void write_mesh_header(const MeshHeader& h, char* out);
/// Size of a value holding `vertex_count` float64 positions.
inline std::size_t positions_value_bytes(std::size_t vertex_count) { return kMeshHeaderBytes + 24 * vertex_count; }
/// Header + positions into `out` (which has positions_value_bytes(...) bytes).
void write_positions_value(std::int64_t template_id, const double* xyz, std::size_t vertex_count, char* out);

}  // namespace bodyspace::query
