#include "mesh/draco_io.h"

#include <draco/compression/decode.h>
#include <draco/compression/encode.h>
#include <draco/mesh/mesh.h>

#include "common/errors.h"
#include "common/file_util.h"
#include "mesh/read_limits.h"

namespace bodyspace::mesh {
namespace {
int add_attribute(draco::Mesh& dm, draco::GeometryAttribute::Type type, int components, Eigen::Index rows,
                  const double* data) {
  draco::GeometryAttribute ga;
  ga.Init(type, nullptr, static_cast<std::uint8_t>(components), draco::DT_FLOAT32, false,
          static_cast<std::int64_t>(sizeof(float)) * components, 0);
  const int id = dm.AddAttribute(ga, true, static_cast<std::uint32_t>(rows));
  float v[3];
  for (Eigen::Index i = 0; i < rows; ++i) {
    for (int c = 0; c < components; ++c) v[c] = static_cast<float>(data[i * components + c]);
    dm.attribute(id)->SetAttributeValue(draco::AttributeValueIndex(static_cast<std::uint32_t>(i)), v);
  }
  return id;
}
// A varint of Draco's bitstream (7 bits a byte, low first) at `at`; false past the end.
bool read_varint(std::string_view bytes, std::size_t& at, std::uint64_t& value) {
  value = 0;
  for (int shift = 0; shift < 64 && at < bytes.size(); shift += 7) {
    const auto b = static_cast<std::uint8_t>(bytes[at++]);
    value |= static_cast<std::uint64_t>(b & 0x7f) << shift;
    if (!(b & 0x80)) return true;
  }
  return false;
}

// Draco's decoder sizes its tables from the counts a file's header claims before it reads what
// they count: an 87-byte file claiming billions of faces made it reserve gigabytes (found by
// fuzz_drc). So the counts are read here first, from the bitstream that Draco has written since
// 2018 (version 2.2), and checked against the read limits and against what the file's size
// can hold: no real mesh takes less than a byte for 512 faces (a body takes 1.5 bytes a face).
void check_claimed_counts(std::string_view bytes, std::string_view source) {
  const std::string src(source);
  if (bytes.size() < 11 || bytes.substr(0, 5) != "DRACO") return;  // Draco's own error says what it is not
  const int major = static_cast<std::uint8_t>(bytes[5]), minor = static_cast<std::uint8_t>(bytes[6]);
  const int type = static_cast<std::uint8_t>(bytes[7]), method = static_cast<std::uint8_t>(bytes[8]);
  const int flags = static_cast<std::uint8_t>(bytes[9]) | static_cast<std::uint8_t>(bytes[10]) << 8;
  if (major != 2 || minor != 2)
    throw_input(src + ": Draco bitstream version " + std::to_string(major) + "." + std::to_string(minor) +
                "; bodyspace reads 2.2, what Draco has written since 2018 (encode the mesh again with a newer draco_encoder)");
  if (type != 1) throw_input(src + ": a Draco point cloud, not a triangle mesh");
  if (flags & 0x8000) throw_input(src + ": a Draco file with metadata, which bodyspace does not read (encode it without)");
  std::size_t at = 11;
  std::uint64_t faces = 0, points = 0;
  bool read = false;
  if (method == 0) {  // sequential: faces, points
    read = read_varint(bytes, at, faces) && read_varint(bytes, at, points);
  } else if (method == 1) {  // edgebreaker: the traversal's type, then vertices, faces
    ++at;
    read = read_varint(bytes, at, points) && read_varint(bytes, at, faces);
  } else {
    throw_input(src + ": unknown Draco encoding method " + std::to_string(method));
  }
  if (!read) throw_input(src + ": a Draco file cut short in its header");
  const ReadLimits limits = read_limits();
  check_vertex_count(points, limits, src);
  check_triangle_count(faces, limits, src);
  const std::uint64_t most = 512 * static_cast<std::uint64_t>(bytes.size());
  if (faces > most || points > most)
    throw_input(src + ": a Draco file of " + std::to_string(bytes.size()) + " bytes claims " + std::to_string(faces) + " triangles and " +
                std::to_string(points) + " vertices, more than it can hold");
}

}  // namespace

std::string serialize_drc(const Mesh& mesh) {
  draco::Mesh dm;
  dm.set_num_points(static_cast<std::uint32_t>(mesh.vertex_count()));
  add_attribute(dm, draco::GeometryAttribute::POSITION, 3, mesh.positions.rows(), mesh.positions.data());
  if (mesh.has_uvs()) add_attribute(dm, draco::GeometryAttribute::TEX_COORD, 2, mesh.uvs.rows(), mesh.uvs.data());
  dm.SetNumFaces(static_cast<size_t>(mesh.triangle_count()));
  for (Eigen::Index f = 0; f < mesh.triangles.rows(); ++f) {
    draco::Mesh::Face face;
    for (int k = 0; k < 3; ++k) face[k] = draco::PointIndex(static_cast<std::uint32_t>(mesh.triangles(f, k)));
    dm.SetFace(draco::FaceIndex(static_cast<std::uint32_t>(f)), face);
  }
  draco::Encoder encoder;
  encoder.SetEncodingMethod(draco::MESH_SEQUENTIAL_ENCODING);
  encoder.SetAttributeQuantization(draco::GeometryAttribute::POSITION, 14);
  encoder.SetAttributeQuantization(draco::GeometryAttribute::TEX_COORD, 12);
  draco::EncoderBuffer buffer;
  const draco::Status status = encoder.EncodeMeshToBuffer(dm, &buffer);
  if (!status.ok()) throw_internal(std::string("Draco could not encode the mesh: ") + status.error_msg());
  return std::string(buffer.data(), buffer.size());
}

void write_drc(const Mesh& mesh, const std::filesystem::path& path) { write_file_atomic(path, serialize_drc(mesh)); }

Mesh parse_drc(std::string_view bytes, std::string_view source) {
  check_claimed_counts(bytes, source);
  draco::DecoderBuffer buffer;
  buffer.Init(bytes.data(), bytes.size());
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
  if (!decoded.ok()) throw_input(std::string(source) + ": not a Draco mesh: " + decoded.status().error_msg());
  const std::unique_ptr<draco::Mesh> dm = std::move(decoded).value();
  const draco::PointAttribute* pos = dm->GetNamedAttribute(draco::GeometryAttribute::POSITION);
  if (!pos || pos->num_components() != 3) throw_input(std::string(source) + ": a Draco file without 3-D positions");
  // Only float attributes are read: Draco's conversion from a bool attribute loads bytes
  // as bool whatever they hold (undefined behaviour; found by fuzz_drc).
  if (pos->data_type() != draco::DT_FLOAT32)
    throw_input(std::string(source) + ": Draco positions must be 32-bit floats (data type " + std::to_string(pos->data_type()) + ")");
  const draco::PointAttribute* uv = dm->GetNamedAttribute(draco::GeometryAttribute::TEX_COORD);
  if (uv && uv->data_type() != draco::DT_FLOAT32) uv = nullptr;  // texture coordinates of another type are left out
  // Draco has allocated its own mesh by now (bounded by the header's checked counts); ours is
  // checked against the limits before it is allocated.
  const ReadLimits limits = read_limits();
  check_vertex_count(dm->num_points(), limits, std::string(source));
  check_triangle_count(dm->num_faces(), limits, std::string(source));
  Mesh m;
  const auto n = static_cast<Eigen::Index>(dm->num_points());
  m.positions.resize(n, 3);
  if (uv && uv->num_components() == 2) m.uvs.resize(n, 2);
  float v[3];
  for (Eigen::Index i = 0; i < n; ++i) {
    const draco::PointIndex p(static_cast<std::uint32_t>(i));
    pos->ConvertValue<float, 3>(pos->mapped_index(p), v);
    for (int c = 0; c < 3; ++c) m.positions(i, c) = v[c];
    if (m.has_uvs()) {
      uv->ConvertValue<float, 2>(uv->mapped_index(p), v);
      m.uvs(i, 0) = v[0];
      m.uvs(i, 1) = v[1];
    }
  }
  m.triangles.resize(static_cast<Eigen::Index>(dm->num_faces()), 3);
  for (Eigen::Index f = 0; f < m.triangles.rows(); ++f) {
    const auto& face = dm->face(draco::FaceIndex(static_cast<std::uint32_t>(f)));
    for (int k = 0; k < 3; ++k) m.triangles(f, k) = static_cast<int>(face[k].value());
  }
  m.validate(source);
  return m;
}

Mesh read_drc(const std::filesystem::path& path) { return parse_drc(read_file(path), path.string()); }

}  // namespace bodyspace::mesh
