#include "mesh/obj_io.h"

#include <charconv>
#include <cmath>
#include <cstring>

#include "common/errors.h"
#include "common/file_util.h"
#include "common/text.h"
#include "mesh/read_limits.h"

namespace bodyspace::mesh {
namespace {

class LineParser {
 public:
  LineParser(std::string_view line, const std::string& src, int line_no) : s_(line), src_(src), line_no_(line_no) {}

  bool at_end() {
    skip_space();
    return pos_ >= s_.size();
  }
  std::string_view word() {
    skip_space();
    const size_t start = pos_;
    while (pos_ < s_.size() && s_[pos_] != ' ' && s_[pos_] != '\t') ++pos_;
    return s_.substr(start, pos_ - start);
  }
  double number(const char* what) {
    std::string_view w = word();
    if (w.empty()) fail(std::string("missing ") + what);
    if (w.size() > 1 && w[0] == '+') w.remove_prefix(1);
    double v = 0;
    const auto [p, ec] = std::from_chars(w.data(), w.data() + w.size(), v);
    if (ec != std::errc() || p != w.data() + w.size())
      fail(std::string("expected a number for ") + what + ", found '" + std::string(w) + "'");
    if (!std::isfinite(v)) fail(std::string(what) + " is not finite");
    return v;
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw_input(src_ + ":" + std::to_string(line_no_) + ": " + what);
  }

 private:
  void skip_space() {
    while (pos_ < s_.size() && (s_[pos_] == ' ' || s_[pos_] == '\t')) ++pos_;
  }
  std::string_view s_;
  size_t pos_ = 0;
  const std::string& src_;
  int line_no_;
};

// Resolves a 1-based (or negative, relative) OBJ index against a table of `count` rows.
int resolve_index(std::string_view text, long long count, const char* table, const LineParser& lp) {
  long long idx = 0;
  const auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), idx);
  if (ec != std::errc() || p != text.data() + text.size())
    lp.fail(std::string("malformed ") + table + " index '" + std::string(text) + "'");
  const long long resolved = idx > 0 ? idx - 1 : count + idx;
  if (idx == 0 || resolved < 0 || resolved >= count)
    lp.fail(std::string(table) + " index " + std::to_string(idx) + " is out of range (" + std::to_string(count) +
            " defined so far)");
  return static_cast<int>(resolved);
}

}  // namespace

int ObjFile::find_group(std::string_view name) const {
  for (size_t i = 0; i < group_names.size(); ++i)
    if (group_names[i] == name) return static_cast<int>(i);
  return -1;
}

namespace {

// One pass over an OBJ's lines: the tables (v, vt, vn) and the fan-triangulated faces are
// gathered in flat arrays and moved into an ObjFile at the end.
class ObjParser {
 public:
  explicit ObjParser(std::string_view source) : src_(source), limits_(read_limits()) {}

  void parse_line(std::string_view line, int line_no) {
    LineParser lp(line, src_, line_no);
    const std::string_view key = lp.word();
    if (key.empty() || key[0] == '#') return;
    if (key == "v") {
      parse_vertex(lp, line_no);
    } else if (key == "vt") {
      uv_.push_back(lp.number("u"));
      uv_.push_back(lp.at_end() ? 0.0 : lp.number("v"));
    } else if (key == "vn") {
      for (const char* c : {"nx", "ny", "nz"}) nrm_.push_back(lp.number(c));
    } else if (key == "f") {
      parse_face(lp, line_no);
    } else if (key == "g" || key == "o") {
      const std::string_view name = lp.word();
      current_group_ = group_index(name);
    }
    // usemtl, mtllib, s, l, p and others carry nothing the mesh keeps.
  }

  ObjFile finish() {
    copy_tables();
    if (!uv_.empty()) assign_vertex_uvs(obj_);
    return std::move(obj_);
  }

 private:
  void parse_vertex(LineParser& lp, int line_no) {
    if (pos_.size() / 3 == limits_.vertices) check_vertex_count(limits_.vertices + 1, limits_, src_ + ":" + std::to_string(line_no));
    for (const char* c : {"x", "y", "z"}) pos_.push_back(lp.number(c));
    // Optional: w (ignored) or an r g b colour extension.
    std::vector<double> extra;
    while (!lp.at_end()) extra.push_back(lp.number("extra vertex value"));
    if (extra.size() >= 3) {
      any_color_ = true;
      for (int k = 0; k < 3; ++k) {
        const double c = extra[static_cast<size_t>(k)];
        col_.push_back(static_cast<std::uint8_t>(std::lround(std::clamp(c <= 1.0 ? c * 255.0 : c, 0.0, 255.0))));
      }
    } else {
      col_.insert(col_.end(), {0, 0, 0});
    }
  }

  void parse_face(LineParser& lp, int line_no) {
    read_corners(lp);
    if (poly_v_.size() < 3)
      lp.fail("a face needs at least 3 corners, this one has " + std::to_string(poly_v_.size()));
    if (current_group_ < 0) current_group_ = group_index("");
    if (tri_.size() / 3 + poly_v_.size() - 2 > limits_.triangles)
      check_triangle_count(tri_.size() / 3 + poly_v_.size() - 2, limits_, src_ + ":" + std::to_string(line_no));
    // A fan from the first corner: convex polygons come out as the writer meant them.
    for (size_t k = 1; k + 1 < poly_v_.size(); ++k) {
      tri_.insert(tri_.end(), {poly_v_[0], poly_v_[k], poly_v_[k + 1]});
      tri_uv_.insert(tri_uv_.end(), {poly_t_[0], poly_t_[k], poly_t_[k + 1]});
      obj_.triangle_group.push_back(current_group_);
      obj_.triangle_polygon.push_back(polygon_count_);
    }
    ++polygon_count_;
  }

  // The v, v/t, v//n or v/t/n corners of a face into poly_v_ and poly_t_ (-1: no texture
  // coordinate); normal indices are checked but not kept.
  void read_corners(LineParser& lp) {
    poly_v_.clear();
    poly_t_.clear();
    const auto nv = static_cast<long long>(pos_.size() / 3);
    const auto nt = static_cast<long long>(uv_.size() / 2);
    const auto nn = static_cast<long long>(nrm_.size() / 3);
    while (!lp.at_end()) {
      const std::string_view corner = lp.word();
      const size_t s1 = corner.find('/');
      const std::string_view vtext = corner.substr(0, s1);
      poly_v_.push_back(resolve_index(vtext, nv, "vertex", lp));
      int t = -1;
      if (s1 != std::string_view::npos) {
        const std::string_view rest = corner.substr(s1 + 1);
        const size_t s2 = rest.find('/');
        const std::string_view ttext = rest.substr(0, s2);
        if (!ttext.empty()) t = resolve_index(ttext, nt, "texture coordinate", lp);
        if (s2 != std::string_view::npos && s2 + 1 < rest.size())
          (void)resolve_index(rest.substr(s2 + 1), nn, "normal", lp);
      }
      poly_t_.push_back(t);
    }
  }

  int group_index(std::string_view name) {
    int g = obj_.find_group(name);
    if (g < 0) {
      obj_.group_names.emplace_back(name);
      g = static_cast<int>(obj_.group_names.size()) - 1;
    }
    return g;
  }

  // The flat arrays into the ObjFile's matrices (row-major, as they were read).
  void copy_tables() {
    const auto n = static_cast<Eigen::Index>(pos_.size() / 3);
    obj_.mesh.positions.resize(n, 3);
    if (n) std::memcpy(obj_.mesh.positions.data(), pos_.data(), pos_.size() * sizeof(double));
    if (any_color_) {
      obj_.mesh.colors.resize(n, 3);
      std::memcpy(obj_.mesh.colors.data(), col_.data(), col_.size());
    }
    const auto f = static_cast<Eigen::Index>(tri_.size() / 3);
    obj_.mesh.triangles.resize(f, 3);
    obj_.corner_texcoords.resize(f, 3);
    if (f) {
      std::memcpy(obj_.mesh.triangles.data(), tri_.data(), tri_.size() * sizeof(int));
      std::memcpy(obj_.corner_texcoords.data(), tri_uv_.data(), tri_uv_.size() * sizeof(int));
    }
    obj_.texcoords.resize(static_cast<Eigen::Index>(uv_.size() / 2), 2);
    if (!uv_.empty()) std::memcpy(obj_.texcoords.data(), uv_.data(), uv_.size() * sizeof(double));
  }

  // One UV per vertex: the first one it is used with (seams keep the other sides' UVs
  // in corner_texcoords).
  static void assign_vertex_uvs(ObjFile& obj) {
    const Eigen::Index n = obj.mesh.positions.rows();
    obj.mesh.uvs.setZero(n, 2);
    std::vector<char> seen(static_cast<size_t>(n), 0);
    for (Eigen::Index t = 0; t < obj.mesh.triangles.rows(); ++t)
      for (int k = 0; k < 3; ++k) {
        const int v = obj.mesh.triangles(t, k), c = obj.corner_texcoords(t, k);
        if (c >= 0 && !seen[static_cast<size_t>(v)]) {
          seen[static_cast<size_t>(v)] = 1;
          obj.mesh.uvs.row(v) = obj.texcoords.row(c);
        }
      }
  }

  const std::string src_;
  const ReadLimits limits_;
  std::vector<double> pos_, uv_, nrm_;
  std::vector<std::uint8_t> col_;
  std::vector<int> tri_, tri_uv_;
  ObjFile obj_;
  int current_group_ = -1;
  int polygon_count_ = 0;
  bool any_color_ = false;
  std::vector<int> poly_v_, poly_t_;
};

}  // namespace

ObjFile parse_obj(std::string_view bytes, std::string_view source) {
  ObjParser parser(source);
  for_each_line(bytes, [&](std::string_view line, int line_no) { parser.parse_line(line, line_no); });
  return parser.finish();
}

ObjFile read_obj(const std::filesystem::path& path) { return parse_obj(read_file(path), path.string()); }

Mesh select_group(const ObjFile& obj, std::string_view group, std::vector<int>* vertex_map) {
  const int g = obj.find_group(group);
  if (g < 0) throw_input("OBJ has no group named '" + std::string(group) + "'");
  const Mesh& all = obj.mesh;
  std::vector<int> new_id(static_cast<size_t>(all.vertex_count()), -1);
  int used = 0;
  for (int t = 0; t < all.triangle_count(); ++t)
    if (obj.triangle_group[static_cast<size_t>(t)] == g)
      for (int k = 0; k < 3; ++k) new_id[static_cast<size_t>(all.triangles(t, k))] = 0;
  std::vector<int> old_id;
  for (int v = 0; v < all.vertex_count(); ++v)
    if (new_id[static_cast<size_t>(v)] == 0) {
      new_id[static_cast<size_t>(v)] = used++;
      old_id.push_back(v);
    }
  Mesh out;
  out.positions.resize(used, 3);
  if (all.has_uvs()) out.uvs.resize(used, 2);
  if (all.has_colors()) out.colors.resize(used, 3);
  if (all.has_normals()) out.normals.resize(used, 3);
  for (int i = 0; i < used; ++i) {
    const int v = old_id[static_cast<size_t>(i)];
    out.positions.row(i) = all.positions.row(v);
    if (all.has_uvs()) out.uvs.row(i) = all.uvs.row(v);
    if (all.has_colors()) out.colors.row(i) = all.colors.row(v);
    if (all.has_normals()) out.normals.row(i) = all.normals.row(v);
  }
  int count = 0;
  for (int t = 0; t < all.triangle_count(); ++t) count += obj.triangle_group[static_cast<size_t>(t)] == g;
  out.triangles.resize(count, 3);
  int row = 0;
  for (int t = 0; t < all.triangle_count(); ++t)
    if (obj.triangle_group[static_cast<size_t>(t)] == g) {
      for (int k = 0; k < 3; ++k) out.triangles(row, k) = new_id[static_cast<size_t>(all.triangles(t, k))];
      ++row;
    }
  if (vertex_map) *vertex_map = std::move(old_id);
  return out;
}

namespace {
void append_numbers(std::string& out, const char* key, const double* values, int count) {
  char buf[64];
  out += key;
  for (int k = 0; k < count; ++k) {
    const auto [p, ec] = std::to_chars(buf, buf + sizeof(buf), values[k]);
    out += ' ';
    out.append(buf, static_cast<size_t>(p - buf));
  }
  out += '\n';
}

// v, vn and vt lines, then faces; `corner_uv(t, k)` gives the 0-based vt index of a
// corner or -1 when the file has no texture coordinates.
template <typename CornerUv>
std::string write_obj_text(const Mesh& mesh, const Uvs& texcoords, CornerUv&& corner_uv) {
  mesh.validate("mesh to write");
  std::string out = "# written by bodyspace\n";
  out.reserve(static_cast<size_t>(mesh.vertex_count()) * 80 + static_cast<size_t>(mesh.triangle_count()) * 40);
  for (int i = 0; i < mesh.vertex_count(); ++i) {
    const Eigen::RowVector3d p = mesh.positions.row(i);
    append_numbers(out, "v", p.data(), 3);
  }
  for (int i = 0; i < (mesh.has_normals() ? mesh.vertex_count() : 0); ++i) {
    const Eigen::RowVector3d n = mesh.normals.row(i);
    append_numbers(out, "vn", n.data(), 3);
  }
  for (Eigen::Index i = 0; i < texcoords.rows(); ++i) {
    const Eigen::RowVector2d uv = texcoords.row(i);
    append_numbers(out, "vt", uv.data(), 2);
  }
  for (int t = 0; t < mesh.triangle_count(); ++t) {
    out += 'f';
    for (int k = 0; k < 3; ++k) {
      const std::string id = std::to_string(mesh.triangles(t, k) + 1);
      const int c = corner_uv(t, k);
      out += ' ' + id;
      if (c >= 0 || mesh.has_normals()) out += '/' + (c >= 0 ? std::to_string(c + 1) : std::string());
      if (mesh.has_normals()) out += '/' + id;
    }
    out += '\n';
  }
  return out;
}
}  // namespace

std::string serialize_obj(const Mesh& mesh) {
  const bool uvs = mesh.has_uvs();
  return write_obj_text(mesh, uvs ? mesh.uvs : Uvs(0, 2), [&](int t, int k) { return uvs ? mesh.triangles(t, k) : -1; });
}

std::string serialize_obj(const Mesh& mesh, const Uvs& texcoords, const Triangles& corner_texcoords) {
  if (corner_texcoords.rows() != mesh.triangles.rows())
    throw_internal("serialize_obj: one row of corner texture coordinates per triangle is needed");
  if (corner_texcoords.size() && (corner_texcoords.minCoeff() < 0 || corner_texcoords.maxCoeff() >= texcoords.rows()))
    throw_internal("serialize_obj: texture coordinate index out of range");
  return write_obj_text(mesh, texcoords, [&](int t, int k) { return corner_texcoords(t, k); });
}

void write_obj(const Mesh& mesh, const std::filesystem::path& path) { write_file_atomic(path, serialize_obj(mesh)); }

}  // namespace bodyspace::mesh
