#include "store/body_codec.h"

#include <cmath>
#include <cstring>
#include <limits>

#include <draco/compression/decode.h>
#include <draco/compression/encode.h>
#include <draco/point_cloud/point_cloud_builder.h>

#include "common/errors.h"
#include "mesh/topology.h"

namespace bodyspace::store {
namespace {
constexpr char kMagic[4] = {'B', 'S', 'D', '1'};

// The header before Draco's buffer: magic, vertex count, grid step, grid origin, and a
// checksum of the buffer (Draco decodes some truncated buffers without complaint).
struct Header {
  char magic[4];
  std::uint32_t vertices;
  double step;
  float origin[3];
  std::uint32_t checksum;  // FNV-1a 32 of the Draco buffer
};

std::uint32_t fnv1a32(const char* data, size_t size) {
  std::uint32_t h = 2166136261u;
  for (size_t i = 0; i < size; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 16777619u;
  }
  return h;
}
static_assert(sizeof(Header) == 32);

[[noreturn]] void corrupt(const std::string& what, const std::string& why) {
  throw Error(ErrorKind::database, what + ": the stored body cannot be decoded: " + why);
}

// Draco allocates for the point count its buffer declares before anything else can be
// checked, so a damaged or hostile blob claiming 800 million points made it reserve
// gigabytes (found by fuzz_body_codec). The encoder here always writes the same kind of
// buffer: "DRACO", version (2 bytes), encoder type 0 (point cloud), method 0 (sequential),
// flags 0 (no metadata), then the point count as int32. Anything else is refused first.
std::string draco_header_problem(std::string_view draco, Eigen::Index points) {
  constexpr size_t kCountAt = 11;
  if (draco.size() < kCountAt + 4 || draco.substr(0, 5) != "DRACO") return "no Draco buffer after the header";
  if (draco[7] != 0 || draco[8] != 0 || draco[9] != 0 || draco[10] != 0)
    return "the Draco buffer is not a sequentially coded point cloud without metadata";
  std::int32_t declared = 0;
  std::memcpy(&declared, draco.data() + kCountAt, sizeof declared);
  if (declared != points)
    return "the Draco buffer declares " + std::to_string(declared) + " points, the template has " + std::to_string(points);
  return {};
}

// floor(a / b) for b > 0 and |a| < 2^52, without a 64-bit integer division (a third of the
// decode's own time went to three of them a vertex): the truncated double estimate a * (1 / b)
// is off by at most one, and one integer step either way makes it exact, so the result is the
// same as the division's, which the stored format depends on.
inline std::int64_t floor_div(std::int64_t a, std::int64_t b, double inverse_b) {
  auto q = static_cast<std::int64_t>(static_cast<double>(a) * inverse_b);  // truncated: floor or one above
  if (q * b > a) --q;
  else if ((q + 1) * b <= a) ++q;
  return q;
}

// Rounded mean of the already-visited neighbours' grid values (0 when none). `inverse[c]` is
// 1 / (2c). The sums stay far inside floor_div's range: a body's grid values are a few
// thousand steps, and decode refuses any outside int32.
inline void predict(const std::int32_t* q, const int* parents, int count, const double* inverse, std::int32_t pred[3]) {
  if (count == 0) {
    pred[0] = pred[1] = pred[2] = 0;
    return;
  }
  std::int64_t s[3] = {0, 0, 0};
  for (int k = 0; k < count; ++k) {
    const std::int32_t* p = q + 3 * static_cast<std::ptrdiff_t>(parents[k]);
    s[0] += p[0], s[1] += p[1], s[2] += p[2];
  }
  // Floor division, the same on both sides for negative sums.
  for (int c = 0; c < 3; ++c) pred[c] = static_cast<std::int32_t>(floor_div(2 * s[c] + count, 2 * count, inverse[count]));
}
}  // namespace

BodyCodec::BodyCodec(const mesh::Points& reference, const mesh::Triangles& triangles) : reference_(reference) {
  const int n = static_cast<int>(reference.rows());
  if (n == 0) throw_input("a codec needs a template with vertices");
  if (triangles.size() && (triangles.minCoeff() < 0 || triangles.maxCoeff() >= n))
    throw_input("the template's triangles name vertices outside its " + std::to_string(n));
  const mesh::Adjacency adj = mesh::vertex_adjacency(triangles, n);
  // Breadth-first from vertex 0, then from the lowest unvisited vertex of each further
  // component (and isolated vertices), neighbours in ascending order: deterministic.
  std::vector<int> position(static_cast<size_t>(n), -1);
  order_.reserve(static_cast<size_t>(n));
  for (int root = 0; root < n; ++root) {
    if (position[static_cast<size_t>(root)] >= 0) continue;
    size_t head = order_.size();
    position[static_cast<size_t>(root)] = static_cast<int>(order_.size());
    order_.push_back(root);
    while (head < order_.size()) {
      const int v = order_[head++];
      std::vector<int> next(adj.neighbors.begin() + adj.offsets[static_cast<size_t>(v)],
                            adj.neighbors.begin() + adj.offsets[static_cast<size_t>(v) + 1]);
      std::sort(next.begin(), next.end());
      for (int w : next)
        if (position[static_cast<size_t>(w)] < 0) {
          position[static_cast<size_t>(w)] = static_cast<int>(order_.size());
          order_.push_back(w);
        }
    }
  }
  parent_offsets_.assign(1, 0);
  for (size_t i = 0; i < order_.size(); ++i) {
    const int v = order_[i];
    for (int k = adj.offsets[static_cast<size_t>(v)]; k < adj.offsets[static_cast<size_t>(v) + 1]; ++k) {
      const int w = adj.neighbors[static_cast<size_t>(k)];
      if (position[static_cast<size_t>(w)] < static_cast<int>(i)) parents_.push_back(w);
    }
    parent_offsets_.push_back(static_cast<int>(parents_.size()));
  }
  int most = 0;
  for (size_t k = 0; k + 1 < parent_offsets_.size(); ++k) most = std::max(most, parent_offsets_[k + 1] - parent_offsets_[k]);
  inverse_twice_.assign(static_cast<size_t>(most) + 1, 0.0);
  for (int c = 1; c <= most; ++c) inverse_twice_[static_cast<size_t>(c)] = 1.0 / (2.0 * c);
}

EncodedBody BodyCodec::encode(const mesh::Points& positions, const CodecOptions& o, mesh::Points* decoded) const {
  const auto n = reference_.rows();
  if (positions.rows() != n)
    throw_input("a body of " + std::to_string(positions.rows()) + " vertices does not fit a template of " + std::to_string(n));
  if (!positions.allFinite()) throw_input("a body with a coordinate that is not a finite number cannot be stored");
  if (!(o.max_error_m > 0)) throw_usage("the codec's maximum error must be > 0");
  const mesh::Points d = positions - reference_;
  Header h{};
  std::memcpy(h.magic, kMagic, 4);
  h.vertices = static_cast<std::uint32_t>(n);
  // Rounding to the grid errs by half a step; the float origin and float arithmetic add a
  // hair, so the step leaves 2 % for them.
  h.step = 2 * o.max_error_m * 0.98;
  double range = 0;
  for (int c = 0; c < 3; ++c) {
    h.origin[c] = static_cast<float>(d.col(c).minCoeff());
    range = std::max(range, d.col(c).maxCoeff() - h.origin[c]);
  }
  if (range / h.step > 1e9) throw_input("a body spans too far from the template to be stored at this precision");
  std::vector<std::int32_t> q(static_cast<size_t>(3 * n));
  for (Eigen::Index i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c)
      q[static_cast<size_t>(3 * i + c)] = static_cast<std::int32_t>(std::lround((d(i, c) - h.origin[c]) / h.step));
  std::vector<std::int32_t> residual(static_cast<size_t>(3 * n));
  for (size_t k = 0; k < order_.size(); ++k) {
    std::int32_t pred[3];
    predict(q.data(), parents_.data() + parent_offsets_[k], parent_offsets_[k + 1] - parent_offsets_[k], inverse_twice_.data(), pred);
    const int v = order_[k];
    for (int c = 0; c < 3; ++c) residual[3 * k + c] = q[3 * static_cast<size_t>(v) + static_cast<size_t>(c)] - pred[c];
  }
  draco::PointCloudBuilder builder;
  builder.Start(static_cast<draco::PointIndex::ValueType>(n));
  const int att = builder.AddAttribute(draco::GeometryAttribute::GENERIC, 3, draco::DT_INT32);
  builder.SetAttributeValuesForAllPoints(att, residual.data(), 3 * sizeof(std::int32_t));
  const std::unique_ptr<draco::PointCloud> cloud = builder.Finalize(false);  // keep every point, in order
  if (!cloud) throw_internal("Draco could not build the point cloud");
  draco::Encoder encoder;
  encoder.SetEncodingMethod(draco::POINT_CLOUD_SEQUENTIAL_ENCODING);
  encoder.SetSpeedOptions(o.speed, o.speed);
  if (!encoder.SetAttributePredictionScheme(draco::GeometryAttribute::GENERIC, draco::PREDICTION_NONE).ok())
    throw_internal("Draco refused PREDICTION_NONE");
  draco::EncoderBuffer buffer;
  const draco::Status status = encoder.EncodePointCloudToBuffer(*cloud, &buffer);
  if (!status.ok()) throw_internal(std::string("Draco could not encode a body: ") + status.error_msg());
  h.checksum = fnv1a32(buffer.data(), buffer.size());
  EncodedBody out;
  out.bytes.resize(sizeof(Header) + buffer.size());
  std::memcpy(out.bytes.data(), &h, sizeof(Header));
  std::memcpy(out.bytes.data() + sizeof(Header), buffer.data(), buffer.size());
  out.quantization_bits = std::max(1, static_cast<int>(std::ceil(std::log2(range / h.step + 1))));
  mesh::Points back = decode(out.bytes, "a body just encoded");
  out.max_error_m = (back - positions).cwiseAbs().maxCoeff();
  if (decoded) *decoded = std::move(back);
  if (out.max_error_m > o.max_error_m) throw_internal("the codec missed its error bound: " + std::to_string(out.max_error_m));
  return out;
}

std::string BodyCodec::damage(std::string_view bytes) const {
  const auto n = reference_.rows();
  if (bytes.size() < sizeof(Header)) return "only " + std::to_string(bytes.size()) + " bytes";
  Header h;
  std::memcpy(&h, bytes.data(), sizeof(Header));
  if (std::memcmp(h.magic, kMagic, 4) != 0) return "not a bodyspace body (bad magic)";
  if (static_cast<Eigen::Index>(h.vertices) != n) return std::to_string(h.vertices) + " vertices, the template has " + std::to_string(n);
  if (!(h.step > 0) || !std::isfinite(h.step)) return "bad grid step";
  if (fnv1a32(bytes.data() + sizeof(Header), bytes.size() - sizeof(Header)) != h.checksum) return "checksum mismatch (truncated or damaged)";
  return draco_header_problem(bytes.substr(sizeof(Header)), n);
}

void BodyCodec::decode(std::string_view bytes, mesh::Points& out, const std::string& what) const {
  const auto n = reference_.rows();
  if (const std::string why = damage(bytes); !why.empty()) corrupt(what, why);
  Header h;
  std::memcpy(&h, bytes.data(), sizeof(Header));
  draco::DecoderBuffer buffer;
  buffer.Init(bytes.data() + sizeof(Header), bytes.size() - sizeof(Header));
  draco::Decoder decoder;
  auto decoded = decoder.DecodePointCloudFromBuffer(&buffer);
  if (!decoded.ok()) corrupt(what, decoded.status().error_msg());
  const std::unique_ptr<draco::PointCloud> cloud = std::move(decoded).value();
  if (static_cast<Eigen::Index>(cloud->num_points()) != n)
    corrupt(what, std::to_string(cloud->num_points()) + " points, the template has " + std::to_string(n));
  const draco::PointAttribute* att = cloud->GetNamedAttribute(draco::GeometryAttribute::GENERIC);
  if (!att || att->num_components() != 3 || att->data_type() != draco::DT_INT32) corrupt(what, "no 3-component integer attribute");
  std::vector<std::int32_t> q(static_cast<size_t>(3 * n));
  if (att->byte_stride() != 3 * static_cast<std::int64_t>(sizeof(std::int32_t))) corrupt(what, "unexpected attribute layout");
  // Read straight from Draco's buffer (ConvertValue per point cost a sixth of the decode time),
  // all at once when its points map one to one onto its values, as a sequential cloud's do.
  const std::uint8_t* values = att->is_mapping_identity() ? att->GetAddress(draco::AttributeValueIndex(0)) : nullptr;
  for (size_t k = 0; k < order_.size(); ++k) {
    std::int32_t r[3];
    std::memcpy(r, values ? values + 12 * k : att->GetAddressOfMappedIndex(draco::PointIndex(static_cast<draco::PointIndex::ValueType>(k))),
                sizeof r);
    std::int32_t pred[3];
    predict(q.data(), parents_.data() + parent_offsets_[k], parent_offsets_[k + 1] - parent_offsets_[k], inverse_twice_.data(), pred);
    const int v = order_[k];
    for (int c = 0; c < 3; ++c) {
      // A residual that takes the value out of int32 is damage (an overflow otherwise; found
      // by fuzz_body_codec): a body's grid values are a few thousand steps.
      const std::int64_t value = std::int64_t{pred[c]} + r[c];
      if (value != static_cast<std::int32_t>(value)) corrupt(what, "a residual is out of range");
      q[3 * static_cast<size_t>(v) + static_cast<size_t>(c)] = static_cast<std::int32_t>(value);
    }
  }
  out.resize(n, 3);
  for (Eigen::Index i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c)
      out(i, c) = reference_(i, c) + h.origin[c] + h.step * static_cast<double>(q[static_cast<size_t>(3 * i + c)]);
}

mesh::Points BodyCodec::decode(std::string_view bytes, const std::string& what) const {
  mesh::Points out;
  decode(bytes, out, what);
  return out;
}

}  // namespace bodyspace::store
