#include "store/rig_codec.h"

#include <algorithm>

#include "common/byte_order.h"
#include "common/errors.h"

namespace bodyspace::store {

namespace {
constexpr std::uint32_t kRigMagic = 0x47495242;  // "BRIG"
constexpr std::uint32_t kRigVersion = 2;

void append_ints(std::string& out, const std::vector<int>& v) {
  append_le<std::uint32_t>(out, static_cast<std::uint32_t>(v.size()));
  for (int x : v) append_le<std::int32_t>(out, x);
}
void append_doubles(std::string& out, const std::vector<double>& v) {
  append_le<std::uint32_t>(out, static_cast<std::uint32_t>(v.size()));
  for (double x : v) append_le<double>(out, x);
}

struct Reader {
  std::string_view bytes;
  const std::string& what;
  std::size_t at = 0;
  void need(std::size_t n) const {
    if (bytes.size() - at < n) throw_data(what + ": the rig is truncated at byte " + std::to_string(at));
  }
  std::uint32_t count(std::size_t item_bytes) {
    need(4);
    const auto n = read_le<std::uint32_t>(bytes, at);
    need(static_cast<std::size_t>(n) * item_bytes);
    return n;
  }
  std::vector<int> ints() {
    std::vector<int> v(count(4));
    for (int& x : v) x = read_le<std::int32_t>(bytes, at);
    return v;
  }
  std::vector<double> doubles() {
    std::vector<double> v(count(8));
    for (double& x : v) x = read_le<double>(bytes, at);
    return v;
  }
};
}  // namespace

std::string encode_rig(const body::BodyRig& rig) {
  std::string out;
  append_le<std::uint32_t>(out, kRigMagic);
  append_le<std::uint32_t>(out, kRigVersion);
  append_le<std::uint32_t>(out, static_cast<std::uint32_t>(rig.joints.size()));
  for (const std::string& name : rig.joints) {
    append_le<std::uint16_t>(out, static_cast<std::uint16_t>(name.size()));
    out += name;
  }
  append_ints(out, rig.parent);
  append_ints(out, rig.head_offsets);
  append_ints(out, rig.head_vertex);
  append_doubles(out, rig.head_weight);
  append_ints(out, rig.skin_offsets);
  append_ints(out, rig.skin_joint);
  append_doubles(out, rig.skin_weight);
  // The shape basis as float32 (unit columns: 7 significant digits are plenty, and it halves the bytes).
  append_le<std::uint32_t>(out, static_cast<std::uint32_t>(rig.shape_basis.cols()));
  for (Eigen::Index c = 0; c < rig.shape_basis.cols(); ++c) {
    append_le<double>(out, rig.shape_variances(c));
    for (Eigen::Index r = 0; r < rig.shape_basis.rows(); ++r) append_le<float>(out, static_cast<float>(rig.shape_basis(r, c)));
  }
  return out;
}

body::BodyRig decode_rig(std::string_view bytes, const std::string& what) {
  Reader r{bytes, what};
  r.need(12);
  if (read_le<std::uint32_t>(bytes, r.at) != kRigMagic) throw_data(what + ": not a bodyspace rig");
  const auto version = read_le<std::uint32_t>(bytes, r.at);
  if (version != kRigVersion) throw_data(what + ": rig version " + std::to_string(version) + " (this build reads " + std::to_string(kRigVersion) + ")");
  body::BodyRig rig;
  const std::uint32_t joints = r.count(2);
  for (std::uint32_t j = 0; j < joints; ++j) {
    r.need(2);
    const auto len = read_le<std::uint16_t>(bytes, r.at);
    r.need(len);
    rig.joints.emplace_back(bytes.substr(r.at, len));
    r.at += len;
  }
  rig.parent = r.ints();
  rig.head_offsets = r.ints();
  rig.head_vertex = r.ints();
  rig.head_weight = r.doubles();
  rig.skin_offsets = r.ints();
  rig.skin_joint = r.ints();
  rig.skin_weight = r.doubles();
  r.need(4);
  const auto basis = read_le<std::uint32_t>(bytes, r.at);
  const auto rows = 3 * static_cast<std::size_t>(std::max(0, static_cast<int>(rig.skin_offsets.size()) - 1));
  // Bounded before multiplying, so that a damaged count cannot wrap the size check around.
  if (basis > 4096 || rows > bytes.size()) throw_data(what + ": a shape basis of " + std::to_string(basis) + " columns");
  r.need(static_cast<std::size_t>(basis) * (8 + 4 * rows));
  rig.shape_basis.resize(static_cast<Eigen::Index>(rows), basis);
  rig.shape_variances.resize(basis);
  for (std::uint32_t c = 0; c < basis; ++c) {
    rig.shape_variances(c) = read_le<double>(bytes, r.at);
    for (std::size_t i = 0; i < rows; ++i) rig.shape_basis(static_cast<Eigen::Index>(i), c) = read_le<float>(bytes, r.at);
  }
  if (r.at != bytes.size()) throw_data(what + ": " + std::to_string(bytes.size() - r.at) + " bytes after the rig");
  rig.validate(what);
  return rig;
}

}  // namespace bodyspace::store
