#include "mesh/ply_io.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <vector>

#include "common/errors.h"
#include "common/file_util.h"
#include "mesh/read_limits.h"

namespace bodyspace::mesh {
namespace {

enum class Scalar { i8, u8, i16, u16, i32, u32, f32, f64 };

bool is_integer(Scalar s) { return s != Scalar::f32 && s != Scalar::f64; }

std::optional<Scalar> parse_scalar(std::string_view name) {
  if (name == "char" || name == "int8") return Scalar::i8;
  if (name == "uchar" || name == "uint8") return Scalar::u8;
  if (name == "short" || name == "int16") return Scalar::i16;
  if (name == "ushort" || name == "uint16") return Scalar::u16;
  if (name == "int" || name == "int32") return Scalar::i32;
  if (name == "uint" || name == "uint32") return Scalar::u32;
  if (name == "float" || name == "float32") return Scalar::f32;
  if (name == "double" || name == "float64") return Scalar::f64;
  return std::nullopt;
}

// What a vertex property means to the mesh; `skip` is read past.
enum class Role { skip, x, y, z, nx, ny, nz, confidence, red, green, blue, u, v, indices };

struct Property {
  std::string name;
  Scalar type = Scalar::f32;
  bool is_list = false;
  Scalar count_type = Scalar::u8;
  Role role = Role::skip;
  int header_line = 0;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;
  int header_line = 0;
};

struct Header {
  PlyFormat format = PlyFormat::ascii;
  std::vector<Element> elements;
  size_t data_offset = 0;  // first byte after "end_header\n"
  int data_line = 0;       // line number of the first data line (ASCII)
};

size_t scalar_bytes(Scalar s) {
  switch (s) {
    case Scalar::i8: case Scalar::u8: return 1;
    case Scalar::i16: case Scalar::u16: return 2;
    case Scalar::i32: case Scalar::u32: case Scalar::f32: return 4;
    case Scalar::f64: return 8;
  }
  return 1;
}

// The fewest bytes one item of the element can take: binary, its fixed properties' sizes
// and its lists' length fields; ASCII, a digit and a separator a value. A declared count
// is checked against the bytes left with this, before anything is allocated for it.
size_t min_item_bytes(const Element& e, PlyFormat format) {
  size_t bytes = 0;
  for (const Property& p : e.properties)
    bytes += format == PlyFormat::ascii ? 2 : scalar_bytes(p.is_list ? p.count_type : p.type);
  return std::max<size_t>(bytes, 1);
}

std::vector<std::string_view> split_words(std::string_view line) {
  std::vector<std::string_view> words;
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t') ++j;
    if (j > i) words.push_back(line.substr(i, j - i));
    i = j;
  }
  return words;
}

Role vertex_role(std::string_view name) {
  if (name == "x") return Role::x;
  if (name == "y") return Role::y;
  if (name == "z") return Role::z;
  if (name == "nx") return Role::nx;
  if (name == "ny") return Role::ny;
  if (name == "nz") return Role::nz;
  if (name == "quality" || name == "confidence") return Role::confidence;
  if (name == "red" || name == "r") return Role::red;
  if (name == "green" || name == "g") return Role::green;
  if (name == "blue" || name == "b") return Role::blue;
  if (name == "s" || name == "u" || name == "texture_u") return Role::u;
  if (name == "t" || name == "v" || name == "texture_v") return Role::v;
  return Role::skip;
}

Header parse_header(std::string_view bytes, const std::string& src) {
  Header header;
  size_t pos = 0;
  int line_no = 0;
  bool saw_format = false;
  auto next_line = [&](std::string_view& line) -> bool {
    if (pos >= bytes.size()) return false;
    size_t end = bytes.find('\n', pos);
    if (end == std::string_view::npos) end = bytes.size();
    line = bytes.substr(pos, end - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos = end + 1;
    ++line_no;
    return true;
  };
  auto fail = [&](const std::string& what) -> void {
    throw_input(src + ":" + std::to_string(line_no) + ": " + what);
  };
  std::string_view line;
  if (!next_line(line) || line != "ply") throw_input(src + ":1: not a PLY file (no 'ply' magic line)");
  for (;;) {
    if (!next_line(line)) throw_input(src + ": PLY header has no 'end_header' line (truncated?)");
    const auto words = split_words(line);
    if (words.empty()) continue;
    const std::string_view key = words[0];
    if (key == "end_header") break;
    if (key == "comment" || key == "obj_info") continue;
    if (key == "format") {
      if (words.size() != 3) fail("malformed format line");
      if (words[1] == "ascii") header.format = PlyFormat::ascii;
      else if (words[1] == "binary_little_endian") header.format = PlyFormat::binary_little_endian;
      else if (words[1] == "binary_big_endian") header.format = PlyFormat::binary_big_endian;
      else fail("unknown PLY format '" + std::string(words[1]) + "'");
      saw_format = true;
    } else if (key == "element") {
      if (words.size() != 3) fail("malformed element line (expected 'element NAME COUNT')");
      Element e;
      e.name = std::string(words[1]);
      e.header_line = line_no;
      const auto [p, ec] = std::from_chars(words[2].data(), words[2].data() + words[2].size(), e.count);
      if (ec != std::errc() || p != words[2].data() + words[2].size())
        fail("element '" + e.name + "' has a count that is not a non-negative integer: '" +
             std::string(words[2]) + "'");
      header.elements.push_back(std::move(e));
    } else if (key == "property") {
      if (header.elements.empty()) fail("property before any element");
      Property prop;
      prop.header_line = line_no;
      if (words.size() >= 2 && words[1] == "list") {
        if (words.size() != 5) fail("malformed list property (expected 'property list COUNT_TYPE ITEM_TYPE NAME')");
        const auto ct = parse_scalar(words[2]);
        const auto it = parse_scalar(words[3]);
        if (!ct) fail("unknown PLY property type '" + std::string(words[2]) + "'");
        if (!it) fail("unknown PLY property type '" + std::string(words[3]) + "'");
        if (!is_integer(*ct)) fail("list count type must be an integer type, not '" + std::string(words[2]) + "'");
        prop.is_list = true;
        prop.count_type = *ct;
        prop.type = *it;
        prop.name = std::string(words[4]);
      } else {
        if (words.size() != 3) fail("malformed property line (expected 'property TYPE NAME')");
        const auto t = parse_scalar(words[1]);
        if (!t) fail("unknown PLY property type '" + std::string(words[1]) + "'");
        prop.type = *t;
        prop.name = std::string(words[2]);
      }
      header.elements.back().properties.push_back(std::move(prop));
    } else {
      fail("unknown PLY header keyword '" + std::string(key) + "'");
    }
  }
  if (!saw_format) throw_input(src + ": PLY header has no format line");
  header.data_offset = pos > bytes.size() ? bytes.size() : pos;
  header.data_line = line_no + 1;
  return header;
}

// ---- value sources: one for binary, one for ASCII, same interface -------------------------

template <bool Swap>
class BinarySource {
 public:
  BinarySource(std::string_view bytes, size_t offset) : p_(bytes.data() + offset), end_(bytes.data() + bytes.size()) {}

  bool has(size_t n) const { return static_cast<size_t>(end_ - p_) >= n; }
  size_t remaining() const { return static_cast<size_t>(end_ - p_); }

  // Reads one value; returns false if the data ends first.
  bool read(Scalar type, double& out) {
    switch (type) {
      case Scalar::i8: { std::int8_t v; if (!get(v)) return false; out = v; return true; }
      case Scalar::u8: { std::uint8_t v; if (!get(v)) return false; out = v; return true; }
      case Scalar::i16: { std::int16_t v; if (!get(v)) return false; out = v; return true; }
      case Scalar::u16: { std::uint16_t v; if (!get(v)) return false; out = v; return true; }
      case Scalar::i32: { std::int32_t v; if (!get(v)) return false; out = v; return true; }
      case Scalar::u32: { std::uint32_t v; if (!get(v)) return false; out = v; return true; }
      case Scalar::f32: { float v; if (!get(v)) return false; out = static_cast<double>(v); return true; }
      case Scalar::f64: { double v; if (!get(v)) return false; out = v; return true; }
    }
    return false;
  }
  std::string where(const std::string& element, std::uint64_t index) const {
    return element + " " + std::to_string(index);
  }

 private:
  template <typename T>
  bool get(T& out) {
    if (static_cast<size_t>(end_ - p_) < sizeof(T)) return false;
    if constexpr (Swap && sizeof(T) > 1) {
      unsigned char tmp[sizeof(T)];
      for (size_t i = 0; i < sizeof(T); ++i) tmp[i] = static_cast<unsigned char>(p_[sizeof(T) - 1 - i]);
      std::memcpy(&out, tmp, sizeof(T));
    } else {
      std::memcpy(&out, p_, sizeof(T));
    }
    p_ += sizeof(T);
    return true;
  }
  const char* p_;
  const char* end_;
};

class AsciiSource {
 public:
  AsciiSource(std::string_view bytes, size_t offset, int first_line, std::string src)
      : p_(bytes.data() + offset), end_(bytes.data() + bytes.size()), line_(first_line), src_(std::move(src)) {}

  size_t remaining() const { return static_cast<size_t>(end_ - p_); }

  bool read(Scalar type, double& out) {
    while (p_ < end_ && (*p_ == ' ' || *p_ == '\t' || *p_ == '\r' || *p_ == '\n')) {
      if (*p_ == '\n') ++line_;
      ++p_;
    }
    if (p_ >= end_) return false;
    const char* start = p_;
    while (p_ < end_ && *p_ != ' ' && *p_ != '\t' && *p_ != '\r' && *p_ != '\n') ++p_;
    std::string_view token(start, static_cast<size_t>(p_ - start));
    // from_chars takes '-' but not a leading '+', which some writers emit.
    if (token.size() > 1 && token[0] == '+') token.remove_prefix(1);
    if (is_integer(type)) {
      long long v = 0;
      const auto [q, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
      if (ec != std::errc() || q != token.data() + token.size())
        throw_input(src_ + ":" + std::to_string(line_) + ": expected an integer, found '" + std::string(token) + "'");
      out = static_cast<double>(v);
    } else {
      double v = 0;
      const auto [q, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
      if (ec != std::errc() || q != token.data() + token.size()) {
        // from_chars rejects "nan"/"inf" spellings with a sign and some exotic forms; say
        // what was found rather than guessing.
        throw_input(src_ + ":" + std::to_string(line_) + ": expected a number, found '" + std::string(token) + "'");
      }
      out = v;
    }
    return true;
  }
  std::string where(const std::string& element, std::uint64_t index) const {
    return std::to_string(line_) + ": " + element + " " + std::to_string(index);
  }

 private:
  const char* p_;
  const char* end_;
  int line_;
  std::string src_;
};

// ---- element readers -----------------------------------------------------------------------

struct Roles {
  bool has_normals = false, has_confidence = false, has_colors = false, has_uvs = false;
};

template <typename Source>
void read_vertices(Source& in, const Element& e, Mesh& mesh, const Roles& roles, const std::string& src,
                   bool colors_are_float) {
  const auto n = static_cast<Eigen::Index>(e.count);
  mesh.positions.resize(n, 3);
  if (roles.has_normals) mesh.normals.setZero(n, 3);
  if (roles.has_confidence) mesh.confidence.setZero(n);
  if (roles.has_colors) mesh.colors.setZero(n, 3);
  if (roles.has_uvs) mesh.uvs.setZero(n, 2);
  double value = 0;
  auto ends_early = [&](std::uint64_t i) {
    throw_input(src + ":" + in.where("vertex", i) + " of " + std::to_string(e.count) +
                ": file ends early (truncated, or the header's count is larger than the data)");
  };
  for (Eigen::Index i = 0; i < n; ++i) {
    for (const Property& p : e.properties) {
      if (p.is_list) {
        if (!in.read(p.count_type, value)) ends_early(static_cast<std::uint64_t>(i));
        if (value < 0) throw_input(src + ":" + in.where("vertex", static_cast<std::uint64_t>(i)) + ": negative list length");
        for (long k = 0; k < static_cast<long>(value); ++k) {
          double ignored;
          if (!in.read(p.type, ignored)) ends_early(static_cast<std::uint64_t>(i));
        }
        continue;
      }
      if (!in.read(p.type, value)) ends_early(static_cast<std::uint64_t>(i));
      if (p.role != Role::skip && !std::isfinite(value))
        throw_input(src + ":" + in.where("vertex", static_cast<std::uint64_t>(i)) + ": property '" + p.name +
                    "' is not finite");
      switch (p.role) {
        case Role::x: mesh.positions(i, 0) = value; break;
        case Role::y: mesh.positions(i, 1) = value; break;
        case Role::z: mesh.positions(i, 2) = value; break;
        case Role::nx: mesh.normals(i, 0) = value; break;
        case Role::ny: mesh.normals(i, 1) = value; break;
        case Role::nz: mesh.normals(i, 2) = value; break;
        case Role::confidence: mesh.confidence(i) = static_cast<float>(value); break;
        case Role::red:
        case Role::green:
        case Role::blue: {
          const int c = p.role == Role::red ? 0 : p.role == Role::green ? 1 : 2;
          double scaled = colors_are_float && !is_integer(p.type) ? value * 255.0
                          : p.type == Scalar::u16                ? value / 257.0
                                                                 : value;
          scaled = std::min(255.0, std::max(0.0, std::round(scaled)));
          mesh.colors(i, c) = static_cast<std::uint8_t>(scaled);
          break;
        }
        case Role::u: mesh.uvs(i, 0) = value; break;
        case Role::v: mesh.uvs(i, 1) = value; break;
        default: break;
      }
    }
  }
}

template <typename Source>
void read_faces(Source& in, const Element& e, std::vector<int>& corners, std::int64_t vertex_count,
                const std::string& src, const ReadLimits& limits) {
  double value = 0;
  auto ends_early = [&](std::uint64_t i) {
    throw_input(src + ":" + in.where("face", i) + " of " + std::to_string(e.count) +
                ": file ends early (truncated, or the header's count is larger than the data)");
  };
  std::vector<int> poly;
  for (std::uint64_t f = 0; f < e.count; ++f) {
    for (const Property& p : e.properties) {
      if (!p.is_list) {
        if (!in.read(p.type, value)) ends_early(f);
        continue;
      }
      if (!in.read(p.count_type, value)) ends_early(f);
      if (value < 0) throw_input(src + ":" + in.where("face", f) + ": negative list length");
      const auto len = static_cast<std::uint64_t>(value);
      if (p.role != Role::indices) {
        for (std::uint64_t k = 0; k < len; ++k)
          if (!in.read(p.type, value)) ends_early(f);
        continue;
      }
      if (len < 3)
        throw_input(src + ":" + in.where("face", f) + ": a face needs at least 3 vertices, this one has " +
                    std::to_string(len));
      if (len > in.remaining()) ends_early(f);
      poly.clear();
      for (std::uint64_t k = 0; k < len; ++k) {
        if (!in.read(p.type, value)) ends_early(f);
        if (value < 0 || (vertex_count >= 0 && value >= static_cast<double>(vertex_count)) ||
            value != std::floor(value) || value > std::numeric_limits<int>::max())
          throw_input(src + ":" + in.where("face", f) + ": vertex index " + std::to_string(static_cast<long long>(value)) +
                      " is out of range (there are " + std::to_string(vertex_count) + " vertices)");
        poly.push_back(static_cast<int>(value));
      }
      // Fan triangulation keeps the polygon's orientation.
      if (corners.size() / 3 + poly.size() - 2 > limits.triangles)
        check_triangle_count(corners.size() / 3 + poly.size() - 2, limits, src + ":" + in.where("face", f));
      for (size_t k = 1; k + 1 < poly.size(); ++k) {
        corners.push_back(poly[0]);
        corners.push_back(poly[k]);
        corners.push_back(poly[k + 1]);
      }
    }
  }
}

template <typename Source>
void skip_element(Source& in, const Element& e, const std::string& src) {
  double value = 0;
  for (std::uint64_t i = 0; i < e.count; ++i) {
    for (const Property& p : e.properties) {
      bool ok = true;
      if (p.is_list) {
        ok = in.read(p.count_type, value);
        if (ok && value < 0) throw_input(src + ":" + in.where(e.name, i) + ": negative list length");
        const auto len = ok ? static_cast<std::uint64_t>(value) : 0;
        if (len > in.remaining()) ok = false;
        for (std::uint64_t k = 0; ok && k < len; ++k) ok = in.read(p.type, value);
      } else {
        ok = in.read(p.type, value);
      }
      if (!ok)
        throw_input(src + ":" + in.where(e.name, i) + " of " + std::to_string(e.count) + ": file ends early (truncated?)");
    }
  }
}

template <typename Source>
Mesh read_body(Source& in, const Header& header, const std::string& src) {
  const ReadLimits limits = read_limits();
  Mesh mesh;
  std::vector<int> corners;
  std::int64_t vertex_count = -1;
  bool saw_vertex = false;
  for (const Element& e : header.elements) {
    // An element without properties holds no bytes, whatever its count says; skip it
    // rather than loop over a count that may be 2^64.
    if (e.properties.empty() && e.name != "vertex") continue;
    // Every other element takes at least one byte per item; a count beyond what is left
    // is a lie (truncation or corruption) and must not drive an allocation or a loop.
    const size_t item_bytes = min_item_bytes(e, header.format);
    if (e.count > in.remaining() / item_bytes)
      throw_input(src + ":" + std::to_string(e.header_line) + ": element '" + e.name + "' declares " +
                  std::to_string(e.count) + " items of at least " + std::to_string(item_bytes) + " bytes but only " +
                  std::to_string(in.remaining()) + " bytes follow the header (truncated?)");
    if (e.name == "vertex") check_vertex_count(e.count, limits, src + ":" + std::to_string(e.header_line));
    if (e.name == "face") check_triangle_count(e.count, limits, src + ":" + std::to_string(e.header_line));
    if (e.name == "vertex" && !saw_vertex) {
      saw_vertex = true;
      if (e.count > static_cast<std::uint64_t>(std::numeric_limits<int>::max()))
        throw_input(src + ":" + std::to_string(e.header_line) + ": too many vertices");
      Roles roles;
      bool has[3] = {false, false, false};
      bool colors_are_float = false;
      for (const Property& p : e.properties) {
        if (p.is_list) continue;
        switch (p.role) {
          case Role::x: has[0] = true; break;
          case Role::y: has[1] = true; break;
          case Role::z: has[2] = true; break;
          case Role::nx: case Role::ny: case Role::nz: roles.has_normals = true; break;
          case Role::confidence: roles.has_confidence = true; break;
          case Role::red: case Role::green: case Role::blue:
            roles.has_colors = true;
            colors_are_float = colors_are_float || !is_integer(p.type);
            break;
          case Role::u: case Role::v: roles.has_uvs = true; break;
          default: break;
        }
      }
      if (!has[0] || !has[1] || !has[2])
        throw_input(src + ":" + std::to_string(e.header_line) + ": element 'vertex' lacks one of the properties x, y, z");
      read_vertices(in, e, mesh, roles, src, colors_are_float);
      vertex_count = static_cast<std::int64_t>(e.count);
    } else if (e.name == "face") {
      corners.reserve(corners.size() + static_cast<size_t>(std::min<std::uint64_t>(e.count, in.remaining())) * 3);
      read_faces(in, e, corners, vertex_count, src, limits);
    } else {
      skip_element(in, e, src);
    }
  }
  if (!saw_vertex) throw_input(src + ": PLY has no 'vertex' element");
  mesh.triangles.resize(static_cast<Eigen::Index>(corners.size() / 3), 3);
  if (!corners.empty()) std::memcpy(mesh.triangles.data(), corners.data(), corners.size() * sizeof(int));
  // Faces given before vertices could not be range-checked while reading.
  mesh.validate(src);
  return mesh;
}

// ---- writing -------------------------------------------------------------------------------

template <typename T>
void put_binary(std::string& out, T value, bool big_endian) {
  char tmp[sizeof(T)];
  std::memcpy(tmp, &value, sizeof(T));
  if (big_endian)
    for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(tmp[i], tmp[sizeof(T) - 1 - i]);
  out.append(tmp, sizeof(T));
}

template <typename T>
void put_ascii(std::string& out, T value) {
  char buf[64];
  const auto [p, ec] = std::to_chars(buf, buf + sizeof(buf), value);
  out.append(buf, static_cast<size_t>(p - buf));
}

}  // namespace

Mesh parse_ply(std::string_view bytes, std::string_view source) {
  const std::string src(source);
  Header header = parse_header(bytes, src);
  for (Element& e : header.elements) {
    for (Property& p : e.properties) {
      if (e.name == "vertex") p.role = vertex_role(p.name);
      if (e.name == "face" && p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index"))
        p.role = Role::indices;
      if (p.role == Role::indices && !is_integer(p.type))
        throw_input(src + ":" + std::to_string(p.header_line) + ": face indices must have an integer type");
    }
  }
  switch (header.format) {
    case PlyFormat::ascii: {
      AsciiSource in(bytes, header.data_offset, header.data_line, src);
      return read_body(in, header, src);
    }
    case PlyFormat::binary_little_endian: {
      BinarySource<std::endian::native == std::endian::big> in(bytes, header.data_offset);
      return read_body(in, header, src);
    }
    case PlyFormat::binary_big_endian: {
      BinarySource<std::endian::native == std::endian::little> in(bytes, header.data_offset);
      return read_body(in, header, src);
    }
  }
  throw_internal("unreachable PLY format");
}

Mesh read_ply(const std::filesystem::path& path) { return parse_ply(read_file(path), path.string()); }

std::string serialize_ply(const Mesh& mesh, const PlyWriteOptions& options) {
  mesh.validate("mesh to write");
  const bool ascii = options.format == PlyFormat::ascii;
  const bool big = options.format == PlyFormat::binary_big_endian;
  const char* real = options.double_precision ? "double" : "float";
  std::string out;
  out += "ply\nformat ";
  out += ascii ? "ascii" : big ? "binary_big_endian" : "binary_little_endian";
  out += " 1.0\ncomment written by bodyspace\n";
  if (!options.comment.empty()) out += "comment " + options.comment + "\n";
  out += "element vertex " + std::to_string(mesh.vertex_count()) + "\n";
  for (const char* c : {"x", "y", "z"}) out += std::string("property ") + real + " " + c + "\n";
  if (mesh.has_normals())
    for (const char* c : {"nx", "ny", "nz"}) out += std::string("property ") + real + " " + c + "\n";
  if (mesh.has_confidence()) out += "property float quality\n";
  if (mesh.has_colors()) out += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  if (mesh.has_uvs()) out += std::string("property ") + real + " s\nproperty " + real + " t\n";
  out += "element face " + std::to_string(mesh.triangle_count()) + "\n";
  out += "property list uchar int vertex_indices\nend_header\n";

  const size_t per_vertex = (options.double_precision ? 8u : 4u) * (3u + (mesh.has_normals() ? 3u : 0u) + (mesh.has_uvs() ? 2u : 0u)) +
                            (mesh.has_confidence() ? 4u : 0u) + (mesh.has_colors() ? 3u : 0u);
  out.reserve(out.size() + (ascii ? 3 : 1) * (per_vertex * static_cast<size_t>(mesh.vertex_count()) +
                                              13u * static_cast<size_t>(mesh.triangle_count())));
  auto put_real = [&](double v) {
    if (ascii) {
      if (options.double_precision) put_ascii(out, v);
      else put_ascii(out, static_cast<float>(v));
    } else if (options.double_precision) {
      put_binary(out, v, big);
    } else {
      put_binary(out, static_cast<float>(v), big);
    }
  };
  auto sep = [&] {
    if (ascii) out += ' ';
  };
  for (int i = 0; i < mesh.vertex_count(); ++i) {
    for (int k = 0; k < 3; ++k) { put_real(mesh.positions(i, k)); sep(); }
    if (mesh.has_normals())
      for (int k = 0; k < 3; ++k) { put_real(mesh.normals(i, k)); sep(); }
    if (mesh.has_confidence()) {
      if (ascii) put_ascii(out, mesh.confidence(i)); else put_binary(out, mesh.confidence(i), big);
      sep();
    }
    if (mesh.has_colors())
      for (int k = 0; k < 3; ++k) {
        if (ascii) put_ascii(out, static_cast<int>(mesh.colors(i, k))); else out += static_cast<char>(mesh.colors(i, k));
        sep();
      }
    if (mesh.has_uvs())
      for (int k = 0; k < 2; ++k) { put_real(mesh.uvs(i, k)); sep(); }
    if (ascii) out.back() = '\n';
  }
  for (int f = 0; f < mesh.triangle_count(); ++f) {
    if (ascii) {
      out += "3";
      for (int k = 0; k < 3; ++k) { out += ' '; put_ascii(out, mesh.triangles(f, k)); }
      out += '\n';
    } else {
      out += static_cast<char>(3);
      for (int k = 0; k < 3; ++k) put_binary(out, static_cast<std::int32_t>(mesh.triangles(f, k)), big);
    }
  }
  return out;
}

void write_ply(const Mesh& mesh, const std::filesystem::path& path, const PlyWriteOptions& options) {
  write_file_atomic(path, serialize_ply(mesh, options));
}

}  // namespace bodyspace::mesh
