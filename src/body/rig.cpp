#include "body/rig.h"

#include <algorithm>
#include <cmath>

#include "common/errors.h"

namespace bodyspace::body {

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

}  // namespace bodyspace::body
