#include "match/body_rig.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "common/byte_order.h"
#include "common/errors.h"

namespace bodyspace::match {

const std::vector<std::string>& major_joints() {
  // Every spine segment: a person bends along the whole spine, and with every second segment
  // left out the torso of a posed scan could not follow (measured on bench_match: posed
  // markerless success 13/16 with spine04 and spine02 missing). The neck keeps one joint: with
  // neck02 as well, neck01, neck02 and head traded a bend between them from one estimate to
  // the next (7 degrees apart on a body made 4 cm taller).
  static const std::vector<std::string> joints = {
      "root",         "spine05",      "spine04",      "spine03",      "spine02",      "spine01",      "neck01",
      "head",         "clavicle.L",   "clavicle.R",   "upperarm01.L", "upperarm01.R", "lowerarm01.L", "lowerarm01.R",
      "wrist.L",      "wrist.R",      "upperleg01.L", "upperleg01.R", "lowerleg01.L", "lowerleg01.R", "foot.L",
      "foot.R"};
  return joints;
}

int BodyRig::joint_index(std::string_view name) const {
  const auto it = std::find(joints.begin(), joints.end(), name);
  return it == joints.end() ? -1 : static_cast<int>(it - joints.begin());
}

int BodyRig::require_joint(std::string_view name) const {
  const int j = joint_index(name);
  if (j >= 0) return j;
  std::string known;
  for (const std::string& n : joints) known += (known.empty() ? "" : ", ") + n;
  throw_usage("unknown joint '" + std::string(name) + "' (the rig's joints: " + known + ")");
}

void BodyRig::validate(const std::string& what) const {
  const auto jc = joints.size();
  auto bad = [&](const std::string& why) { throw_data(what + ": " + why); };
  if (jc == 0 || parent.size() != jc || head_offsets.size() != jc + 1) bad("joint arrays of different lengths");
  if (parent[0] != -1) bad("the first joint is not the root");
  for (size_t j = 1; j < jc; ++j)
    if (parent[j] < 0 || parent[j] >= static_cast<int>(j)) bad("joint '" + joints[j] + "' comes before its parent");
  if (skin_offsets.empty() || skin_offsets.front() != 0 || head_offsets.front() != 0) bad("offsets do not start at 0");
  if (head_vertex.size() != head_weight.size() || static_cast<size_t>(head_offsets.back()) != head_vertex.size())
    bad("joint centres of different lengths");
  if (skin_joint.size() != skin_weight.size() || static_cast<size_t>(skin_offsets.back()) != skin_joint.size())
    bad("skin weights of different lengths");
  for (size_t i = 1; i < head_offsets.size(); ++i)
    if (head_offsets[i] < head_offsets[i - 1]) bad("joint centre offsets decrease");
  for (size_t i = 1; i < skin_offsets.size(); ++i)
    if (skin_offsets[i] < skin_offsets[i - 1]) bad("skin offsets decrease");
  const int n = vertex_count();
  for (int v : head_vertex)
    if (v < 0 || v >= n) bad("a joint centre uses vertex " + std::to_string(v) + " of " + std::to_string(n));
  for (int j : skin_joint)
    if (j < 0 || j >= static_cast<int>(jc)) bad("a skin weight names joint " + std::to_string(j));
  for (double w : skin_weight)
    if (!std::isfinite(w)) bad("a skin weight is not finite");
  for (double w : head_weight)
    if (!std::isfinite(w)) bad("a joint centre weight is not finite");
  if (shape_basis.cols() != shape_variances.size() || (shape_basis.cols() > 0 && shape_basis.rows() != 3 * static_cast<Eigen::Index>(n)))
    bad("a shape basis of the wrong size");
  if (!shape_basis.allFinite() || !shape_variances.allFinite() || (shape_variances.size() > 0 && shape_variances.minCoeff() <= 0))
    bad("a shape basis that is not finite and positive");
}

void set_shape_basis(BodyRig& rig, const Eigen::MatrixXd& directions) {
  if (directions.rows() != 3 * static_cast<Eigen::Index>(rig.vertex_count())) throw_internal("set_shape_basis: directions of another template");
  // Gram-Schmidt twice (numerically as good as QR here, and it keeps each direction's own
  // length as its variance); directions that add nothing new are dropped.
  std::vector<Eigen::VectorXd> kept;
  std::vector<double> variance;
  for (Eigen::Index c = 0; c < directions.cols(); ++c) {
    Eigen::VectorXd d = directions.col(c);
    for (int pass = 0; pass < 2; ++pass)
      for (const auto& q : kept) d -= q.dot(d) * q;
    const double len = d.norm();
    if (!(len > 1e-6 * std::max(1.0, directions.col(c).norm()))) continue;
    kept.push_back(d / len);
    variance.push_back(len * len);
  }
  rig.shape_basis.resize(directions.rows(), static_cast<Eigen::Index>(kept.size()));
  rig.shape_variances.resize(static_cast<Eigen::Index>(kept.size()));
  for (size_t i = 0; i < kept.size(); ++i) {
    rig.shape_basis.col(static_cast<Eigen::Index>(i)) = kept[i];
    rig.shape_variances(static_cast<Eigen::Index>(i)) = variance[i];
  }
}

std::vector<int> dominant_joints(const BodyRig& rig) {
  std::vector<int> out(static_cast<size_t>(rig.vertex_count()), 0);
  for (int v = 0; v < rig.vertex_count(); ++v) {
    double best = -1;
    for (int e = rig.skin_offsets[static_cast<size_t>(v)]; e < rig.skin_offsets[static_cast<size_t>(v) + 1]; ++e)
      if (rig.skin_weight[static_cast<size_t>(e)] > best) {
        best = rig.skin_weight[static_cast<size_t>(e)];
        out[static_cast<size_t>(v)] = rig.skin_joint[static_cast<size_t>(e)];
      }
  }
  return out;
}

mesh::Points joint_centres(const BodyRig& rig, const mesh::Points& body) {
  mesh::Points h = mesh::Points::Zero(rig.joint_count(), 3);
  for (int j = 0; j < rig.joint_count(); ++j)
    for (int e = rig.head_offsets[static_cast<size_t>(j)]; e < rig.head_offsets[static_cast<size_t>(j) + 1]; ++e)
      h.row(j) += rig.head_weight[static_cast<size_t>(e)] * body.row(rig.head_vertex[static_cast<size_t>(e)]);
  return h;
}

BodyRig make_rig(const body::Skeleton& skeleton, const body::SkinWeights& weights, const transfer::JointRegressor& regressor,
                 int vertex_count) {
  if (weights.vertex_count() < vertex_count)
    throw_data("the skin weights cover " + std::to_string(weights.vertex_count()) + " vertices, the template has " +
               std::to_string(vertex_count));
  if (regressor.vertex_count != vertex_count)
    throw_data("the joint regressor is for " + std::to_string(regressor.vertex_count) + " vertices, the template has " +
               std::to_string(vertex_count));
  BodyRig rig;
  // Each skeleton bone's major joint: itself when major, else its nearest major ancestor.
  std::vector<int> major_of(skeleton.bones.size(), -1);
  for (const std::string& name : major_joints())
    if (skeleton.bone_index(name) < 0) throw_data("the skeleton has no bone '" + name + "', which the articulated model needs");
  for (size_t b = 0; b < skeleton.bones.size(); ++b) {
    const body::Bone& bone = skeleton.bones[b];
    const auto it = std::find(major_joints().begin(), major_joints().end(), bone.name);
    if (it != major_joints().end()) {
      rig.parent.push_back(bone.parent < 0 ? -1 : major_of[static_cast<size_t>(bone.parent)]);
      major_of[b] = static_cast<int>(rig.joints.size());
      rig.joints.push_back(bone.name);
    } else {
      major_of[b] = bone.parent < 0 ? -1 : major_of[static_cast<size_t>(bone.parent)];
    }
  }
  if (rig.joints.empty() || rig.joints.front() != "root")
    throw_data("the skeleton's first major bone is '" + (rig.joints.empty() ? std::string() : rig.joints.front()) + "', not the root");
  for (size_t b = 0; b < skeleton.bones.size(); ++b)
    if (major_of[b] < 0) throw_data("bone '" + skeleton.bones[b].name + "' has no major ancestor");
  // Joint centres: the regressor's rows for each major bone's head joint.
  std::map<std::string, int> row;
  for (size_t j = 0; j < regressor.joints.size(); ++j) row[regressor.joints[j]] = static_cast<int>(j);
  rig.head_offsets.push_back(0);
  for (const std::string& name : rig.joints) {
    const std::string& head = skeleton.bones[static_cast<size_t>(skeleton.bone_index(name))].head_joint;
    const auto it = row.find(head);
    if (it == row.end()) throw_data("the joint regressor has no joint '" + head + "' (the head of bone '" + name + "')");
    // Normalised as JointRegressor::apply does, so that a moved body moves its joints exactly.
    const int k0 = regressor.offsets[static_cast<size_t>(it->second)], k1 = regressor.offsets[static_cast<size_t>(it->second) + 1];
    double sum = 0;
    for (int k = k0; k < k1; ++k) sum += regressor.weight[static_cast<size_t>(k)];
    if (!(sum > 0)) throw_data("the joint regressor's joint '" + head + "' has no weight");
    for (int k = k0; k < k1; ++k) {
      rig.head_vertex.push_back(regressor.vertex[static_cast<size_t>(k)]);
      rig.head_weight.push_back(regressor.weight[static_cast<size_t>(k)] / sum);
    }
    rig.head_offsets.push_back(static_cast<int>(rig.head_vertex.size()));
  }
  // Skin weights gathered onto the major joints.
  rig.skin_offsets.reserve(static_cast<size_t>(vertex_count) + 1);
  rig.skin_offsets.push_back(0);
  std::vector<double> gathered(rig.joints.size(), 0.0);
  for (int v = 0; v < vertex_count; ++v) {
    std::fill(gathered.begin(), gathered.end(), 0.0);
    for (int k = weights.offsets[static_cast<size_t>(v)]; k < weights.offsets[static_cast<size_t>(v) + 1]; ++k)
      gathered[static_cast<size_t>(major_of[static_cast<size_t>(weights.bone[static_cast<size_t>(k)])])] += weights.weight[static_cast<size_t>(k)];
    double total = 0;
    for (double w : gathered) total += w;
    if (total <= 0) gathered[0] = total = 1;  // an unweighted vertex moves with the body
    for (size_t j = 0; j < gathered.size(); ++j)
      if (gathered[j] > 0) {
        rig.skin_joint.push_back(static_cast<int>(j));
        rig.skin_weight.push_back(gathered[j] / total);
      }
    rig.skin_offsets.push_back(static_cast<int>(rig.skin_joint.size()));
  }
  rig.validate("the articulated rig");
  return rig;
}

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

std::string encode_rig(const BodyRig& rig) {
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

BodyRig decode_rig(std::string_view bytes, const std::string& what) {
  Reader r{bytes, what};
  r.need(12);
  if (read_le<std::uint32_t>(bytes, r.at) != kRigMagic) throw_data(what + ": not a bodyspace rig");
  const auto version = read_le<std::uint32_t>(bytes, r.at);
  if (version != kRigVersion) throw_data(what + ": rig version " + std::to_string(version) + " (this build reads " + std::to_string(kRigVersion) + ")");
  BodyRig rig;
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

}  // namespace bodyspace::match
