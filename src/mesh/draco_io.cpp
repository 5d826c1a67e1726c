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
  // Draco has allocated its own mesh by now (bounded by the file's size); ours is checked
  // against the limits before it is allocated.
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
