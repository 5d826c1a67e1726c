#include "store/body_codec.h"

#include <cmath>
#include <cstring>
#include <limits>

#include <zlib.h>

#include <draco/compression/decode.h>
#include <draco/compression/entropy/symbol_encoding.h>
#include <draco/core/decoder_buffer.h>
#include <draco/core/encoder_buffer.h>
#include <draco/core/options.h>

#include "common/errors.h"
#include "mesh/topology.h"
#include "store/tagged_symbols.h"

namespace bodyspace::store {
namespace {
// Two layouts share the header. BSD2 (written since issue 17) holds the residuals as Draco's
// entropy-coded symbol stream. BSD1 (read, no longer written) held them as a Draco point
// cloud with one integer attribute: the same rANS coding, behind a container whose decoder
// copied every value one at a time into an attribute buffer, which cost as much as the
// entropy decoding itself.
// Two layouts share the header.
// - BSD2 (written since issue 17): each vertex is predicted by the rounded mean of its two
//   latest-visited neighbours, and the residuals are Draco's entropy-coded symbol stream,
//   checksummed with CRC-32.
// - BSD1 (read, no longer written): each vertex was predicted by the mean of all its visited
//   neighbours, and the residuals were a Draco point cloud with one integer attribute,
//   checksummed with FNV-1a. Draco's point-cloud decoder copies every value one at a time
//   into an attribute buffer, and the division by a varying count is a long chain that the
//   next vertex waits on: together twice the cost of the entropy decoding. The two latest
//   neighbours predict as well (21.2 KB a body against 22.2 KB) with an add and a shift.
constexpr char kMagic[4] = {'B', 'S', 'D', '2'};
constexpr char kMagicPointCloud[4] = {'B', 'S', 'D', '1'};
// The bitstream version the symbol stream is read as: Draco's own when BSD2 was defined.
constexpr std::uint16_t kSymbolStreamVersion = DRACO_BITSTREAM_VERSION(2, 2);

// The header before Draco's bytes: magic, vertex count, grid step, grid origin, and a
// checksum of those bytes (Draco decodes some truncated buffers without complaint).
struct Header {
  char magic[4];
  std::uint32_t vertices;
  double step;
  float origin[3];
  std::uint32_t checksum;  // of the bytes after the header: CRC-32 (BSD2), FNV-1a 32 (BSD1)
};
static_assert(sizeof(Header) == 32);

bool is_point_cloud_layout(const Header& h) { return std::memcmp(h.magic, kMagicPointCloud, 4) == 0; }

std::uint32_t crc32_of(const char* data, size_t size) {
  uLong crc = crc32(0L, Z_NULL, 0);
  // zlib takes a 32-bit length; a body is some tens of kilobytes, but stay general.
  while (size > 0) {
    const auto chunk = static_cast<uInt>(std::min<size_t>(size, 1u << 30));
    crc = crc32(crc, reinterpret_cast<const Bytef*>(data), chunk);
    data += chunk, size -= chunk;
  }
  return static_cast<std::uint32_t>(crc);
}

std::uint32_t fnv1a32(const char* data, size_t size) {
  std::uint32_t h = 2166136261u;
  for (size_t i = 0; i < size; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 16777619u;
  }
  return h;
}

// Residuals to and from Draco's unsigned symbols: 0, -1, 1, -2, ... as 0, 1, 2, 3, ...
inline std::uint32_t fold(std::int32_t r) {
  return r < 0 ? (static_cast<std::uint32_t>(-(r + 1)) << 1) | 1u : static_cast<std::uint32_t>(r) << 1;
}
inline std::int64_t unfold(std::uint32_t s) { return std::int64_t{s >> 1} ^ -std::int64_t{s & 1u}; }  // without a branch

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

// BSD1's prediction: the rounded mean of all the already-visited neighbours' grid values (0
// when none). `q` and `parents` are by visiting position. `inverse[c]` is 1 / (2c). The sums
// stay far inside floor_div's range: decode refuses any grid value outside int32.
inline void predict_from_all(const std::int32_t* q, const int* parents, int count, const double* inverse, std::int32_t pred[3]) {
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

// BSD2's prediction: the rounded mean of two grid values, floor((a + b + 1) / 2); `two` names
// their positions in `q`. A vertex with one visited neighbour names it twice (the mean is
// that value); one with none names the zero after the last grid value.
inline void predict_from_two(const std::int32_t* q, const int* two, std::int32_t pred[3]) {
  const std::int32_t* a = q + 3 * static_cast<std::ptrdiff_t>(two[0]);
  const std::int32_t* b = q + 3 * static_cast<std::ptrdiff_t>(two[1]);
  for (int c = 0; c < 3; ++c) pred[c] = static_cast<std::int32_t>((std::int64_t{a[c]} + b[c] + 1) >> 1);  // >> floors
}

// Adds each residual to its prediction, in visiting order, and places the vertex: `xyz` gets
// reference + origin + step * grid value, row-major by vertex (one pass, so the grid values
// are read back while still in cache). A residual that takes a value out of int32 is damage
// (an overflow otherwise; found by fuzz_body_codec): a body's grid values are a few thousand
// steps.
template <class Predict>
void rebuild(const std::uint32_t* symbols, std::int32_t* q, const std::vector<int>& order, Predict predict, const Header& h,
             const double* reference, double* xyz, const std::string& what) {
  bool out_of_range = false;  // checked once at the end: no branch in the loop's chain
  for (size_t k = 0; k < order.size(); ++k) {
    std::int32_t pred[3];
    predict(k, pred);
    const auto v = 3 * static_cast<size_t>(order[k]);
    for (size_t c = 0; c < 3; ++c) {
      const std::int64_t value = std::int64_t{pred[c]} + unfold(symbols[3 * k + c]);
      out_of_range |= value != static_cast<std::int32_t>(value);
      q[3 * k + c] = static_cast<std::int32_t>(value);
      xyz[v + c] = reference[v + c] + h.origin[c] + h.step * static_cast<double>(value);
    }
  }
  if (out_of_range) corrupt(what, "a residual is out of range");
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
  // Each vertex's already-visited neighbours, by position: all of them (BSD1), and the two
  // latest (BSD2).
  latest_.assign(2 * static_cast<size_t>(n), n);  // n: the zero after the last grid value
  parent_offsets_.assign(1, 0);
  int most = 0;
  for (size_t i = 0; i < order_.size(); ++i) {
    const int v = order_[i];
    const size_t first = parents_.size();
    for (int k = adj.offsets[static_cast<size_t>(v)]; k < adj.offsets[static_cast<size_t>(v) + 1]; ++k) {
      const int p = position[static_cast<size_t>(adj.neighbors[static_cast<size_t>(k)])];
      if (p < static_cast<int>(i)) parents_.push_back(p);
    }
    parent_offsets_.push_back(static_cast<int>(parents_.size()));
    std::vector<int> visited(parents_.begin() + static_cast<std::ptrdiff_t>(first), parents_.end());
    most = std::max(most, static_cast<int>(visited.size()));
    std::sort(visited.begin(), visited.end());
    if (!visited.empty()) {
      latest_[2 * i] = visited.back();
      latest_[2 * i + 1] = visited.size() > 1 ? visited[visited.size() - 2] : visited.back();
    }
  }
  inverse_twice_.assign(static_cast<size_t>(most) + 1, 0.0);
  for (int c = 1; c <= most; ++c) inverse_twice_[static_cast<size_t>(c)] = 1.0 / (2.0 * c);
}

EncodedBody BodyCodec::encode(const mesh::Points& positions, const CodecOptions& o, mesh::Points* decoded) const {
  const auto n = reference_.rows();
  if (positions.rows() != n)
    throw_input("a body of " + std::to_string(positions.rows()) + " vertices does not fit a template of " + std::to_string(n));
  if (!positions.allFinite()) throw_input("a body with a coordinate that is not a finite number cannot be stored");
  if (!(o.max_error_m > 0)) throw_usage("the codec's maximum error must be > 0");
  if (o.speed < 0 || o.speed > 10) throw_usage("the codec's speed must be 0 .. 10");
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
  // Bounded by Draco's encoder, which counts symbols in a table as long as the largest one
  // (32 GB for a 2^31 residual): 2^24 steps (3.3 m at 0.1 mm) keep it under 256 MB, far past
  // any body's displacement from its template.
  if (range / h.step > (1 << 24))
    throw_input("a body spans more than 16.7 million grid steps from the template (" + std::to_string(range) +
                " m): too far to be stored at this precision");
  // Grid values by visiting position, as decode rebuilds them, then the zero that a vertex
  // without visited neighbours is predicted from.
  std::vector<std::int32_t> q(static_cast<size_t>(3 * n + 3), 0);
  for (size_t k = 0; k < order_.size(); ++k)
    for (int c = 0; c < 3; ++c)
      q[3 * k + static_cast<size_t>(c)] = static_cast<std::int32_t>(std::lround((d(order_[k], c) - h.origin[c]) / h.step));
  std::vector<std::uint32_t> symbols(static_cast<size_t>(3 * n));
  for (size_t k = 0; k < order_.size(); ++k) {
    std::int32_t pred[3];
    predict_from_two(q.data(), latest_.data() + 2 * k, pred);
    for (size_t c = 0; c < 3; ++c) symbols[3 * k + c] = fold(q[3 * k + c] - pred[c]);
  }
  // Draco's tagged scheme (rANS-coded bit lengths, then the bits): its decoder is the faster
  // of the two (210 against 280 us a body), and its tables do not grow with the largest
  // residual, where the raw scheme's alphabet would (a vector of 2^31 entries for a body at
  // the edge of the grid's range).
  draco::Options symbol_options;
  draco::SetSymbolEncodingMethod(&symbol_options, draco::SYMBOL_CODING_TAGGED);
  draco::SetSymbolEncodingCompressionLevel(&symbol_options, 10 - o.speed);  // as Draco's attribute coder maps speed
  draco::EncoderBuffer buffer;
  if (!draco::EncodeSymbols(symbols.data(), static_cast<int>(symbols.size()), 3, &symbol_options, &buffer))
    throw_internal("Draco could not entropy-code a body");
  h.checksum = crc32_of(buffer.data(), buffer.size());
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
  const bool point_cloud = is_point_cloud_layout(h);
  if (!point_cloud && std::memcmp(h.magic, kMagic, 4) != 0) return "not a bodyspace body (bad magic)";
  if (static_cast<Eigen::Index>(h.vertices) != n) return std::to_string(h.vertices) + " vertices, the template has " + std::to_string(n);
  if (!(h.step > 0) || !std::isfinite(h.step)) return "bad grid step";
  const char* payload = bytes.data() + sizeof(Header);
  const size_t size = bytes.size() - sizeof(Header);
  if ((point_cloud ? fnv1a32(payload, size) : crc32_of(payload, size)) != h.checksum) return "checksum mismatch (truncated or damaged)";
  return point_cloud ? draco_header_problem(bytes.substr(sizeof(Header)), n) : std::string();
}

void BodyCodec::decode(std::string_view bytes, mesh::Points& out, const std::string& what) const {
  const auto n = reference_.rows();
  const auto values = static_cast<size_t>(3 * n);
  if (const std::string why = damage(bytes); !why.empty()) corrupt(what, why);
  Header h;
  std::memcpy(&h, bytes.data(), sizeof(Header));
  // Scratch per thread, kept between calls: decoding is the hot path of every query over
  // meshes, and a query decodes on several threads at once.
  thread_local std::vector<std::uint32_t> symbols;
  thread_local std::vector<std::int32_t> q;
  symbols.resize(values);
  q.resize(values + 3);
  q[values] = q[values + 1] = q[values + 2] = 0;  // what a vertex with no visited neighbour is predicted from
  out.resize(n, 3);  // row-major, as mesh::Points is
  draco::DecoderBuffer buffer;
  buffer.Init(bytes.data() + sizeof(Header), bytes.size() - sizeof(Header));
  if (!is_point_cloud_layout(h)) {
    buffer.set_bitstream_version(kSymbolStreamVersion);
    if (!decode_tagged_symbols(buffer, static_cast<std::uint32_t>(values), 3, symbols.data())) corrupt(what, "Draco could not decode the residuals");
    rebuild(symbols.data(), q.data(), order_, [&](size_t k, std::int32_t pred[3]) { predict_from_two(q.data(), latest_.data() + 2 * k, pred); }, h,
            reference_.data(), out.data(), what);
  } else {
    draco::Decoder decoder;
    auto decoded = decoder.DecodePointCloudFromBuffer(&buffer);
    if (!decoded.ok()) corrupt(what, decoded.status().error_msg());
    const std::unique_ptr<draco::PointCloud> cloud = std::move(decoded).value();
    if (static_cast<Eigen::Index>(cloud->num_points()) != n)
      corrupt(what, std::to_string(cloud->num_points()) + " points, the template has " + std::to_string(n));
    const draco::PointAttribute* att = cloud->GetNamedAttribute(draco::GeometryAttribute::GENERIC);
    if (!att || att->num_components() != 3 || att->data_type() != draco::DT_INT32) corrupt(what, "no 3-component integer attribute");
    if (att->byte_stride() != 3 * static_cast<std::int64_t>(sizeof(std::int32_t))) corrupt(what, "unexpected attribute layout");
    // Straight from Draco's buffer, all at once when its points map one to one onto its
    // values, as a sequential cloud's do.
    const std::uint8_t* stored = att->is_mapping_identity() ? att->GetAddress(draco::AttributeValueIndex(0)) : nullptr;
    for (size_t k = 0; k < order_.size(); ++k) {
      std::int32_t r[3];
      std::memcpy(r, stored ? stored + 12 * k : att->GetAddressOfMappedIndex(draco::PointIndex(static_cast<draco::PointIndex::ValueType>(k))),
                  sizeof r);
      for (size_t c = 0; c < 3; ++c) symbols[3 * k + c] = fold(r[c]);
    }
    rebuild(symbols.data(), q.data(), order_, [&](size_t k, std::int32_t pred[3]) {
      predict_from_all(q.data(), parents_.data() + parent_offsets_[k], parent_offsets_[k + 1] - parent_offsets_[k], inverse_twice_.data(), pred);
    }, h, reference_.data(), out.data(), what);
  }
}

mesh::Points BodyCodec::decode(std::string_view bytes, const std::string& what) const {
  mesh::Points out;
  decode(bytes, out, what);
  return out;
}

}  // namespace bodyspace::store
