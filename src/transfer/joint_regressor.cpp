#include "transfer/joint_regressor.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "common/embedded.h"
#include "common/errors.h"
#include "common/text.h"
#include "transfer/nnls.h"

namespace bodyspace::transfer {

std::map<std::string, Eigen::Vector3d> JointRegressor::apply(const mesh::Points& body) const {
  if (body.rows() != vertex_count)
    throw_usage("the joint regressor is for bodies of " + std::to_string(vertex_count) + " vertices, not " + std::to_string(body.rows()));
  std::map<std::string, Eigen::Vector3d> out;
  for (std::size_t j = 0; j < joints.size(); ++j) {
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    double sum = 0;
    for (int k = offsets[j]; k < offsets[j + 1]; ++k) {
      p += weight[static_cast<std::size_t>(k)] * body.row(vertex[static_cast<std::size_t>(k)]).transpose();
      sum += weight[static_cast<std::size_t>(k)];
    }
    out[joints[j]] = sum > 0 ? Eigen::Vector3d(p / sum) : p;
  }
  return out;
}

JointRegressor learn_joint_regressor(const std::vector<mesh::Points>& bodies,
                                     const std::vector<std::map<std::string, Eigen::Vector3d>>& joints, const mesh::Points& reference,
                                     const std::map<std::string, Eigen::Vector3d>& reference_joints, const RegressorOptions& options) {
  if (bodies.empty() || bodies.size() != joints.size()) throw_usage("learning a joint regressor needs bodies, each with its joints");
  const auto m = static_cast<Eigen::Index>(bodies.size());
  JointRegressor r;
  r.vertex_count = static_cast<int>(reference.rows());
  r.offsets.push_back(0);
  const int k = std::min<int>(options.candidates, r.vertex_count);
  std::vector<int> order(static_cast<std::size_t>(r.vertex_count));
  for (const auto& entry : reference_joints) {
    // Named copies, not structured bindings: the lambdas below capture them (clang 14
    // cannot capture a binding).
    const std::string& name = entry.first;
    const Eigen::Vector3d at = entry.second;
    // Candidates: the template vertices nearest the joint, and the nearest one in each of
    // many directions around it (a joint inside the trunk has the nearest vertices all on
    // one side; the directions give it the far side too).
    std::iota(order.begin(), order.end(), 0);
    std::partial_sort(order.begin(), order.begin() + k, order.end(), [&](int a, int b) {
      return (reference.row(a).transpose() - at).squaredNorm() < (reference.row(b).transpose() - at).squaredNorm();
    });
    std::vector<int> cand(order.begin(), order.begin() + k);
    for (int d = 0; d < options.directions; ++d) {
      // Fibonacci sphere directions.
      const double z = 1 - 2 * (d + 0.5) / options.directions, rho = std::sqrt(std::max(0.0, 1 - z * z));
      const double phi = d * 2.399963229728653;
      const Eigen::Vector3d u(rho * std::cos(phi), z, rho * std::sin(phi));
      int best = -1;
      double best_d = 1e300;
      for (int v = 0; v < r.vertex_count; ++v) {
        const Eigen::Vector3d e = reference.row(v).transpose() - at;
        const double len = e.norm();
        if (len > 0 && e.dot(u) > 0.9 * len && len < best_d) best_d = len, best = v;
      }
      if (best >= 0 && std::find(cand.begin(), cand.end(), best) == cand.end()) cand.push_back(best);
    }
    const int kc = static_cast<int>(cand.size());
    Eigen::MatrixXd A(3 * m + 1, kc);
    Eigen::VectorXd y(3 * m + 1);
    for (Eigen::Index i = 0; i < m; ++i) {
      const auto& body = bodies[static_cast<std::size_t>(i)];
      const auto it = joints[static_cast<std::size_t>(i)].find(name);
      if (it == joints[static_cast<std::size_t>(i)].end()) throw_usage("body " + std::to_string(i) + " lacks the joint '" + name + "'");
      for (int c = 0; c < 3; ++c) {
        for (int q = 0; q < kc; ++q) A(3 * i + c, q) = body(cand[static_cast<std::size_t>(q)], c);
        y(3 * i + c) = it->second(c);
      }
    }
    A.row(3 * m).setConstant(options.sum_weight);
    y(3 * m) = options.sum_weight;
    const Eigen::VectorXd w = nnls(A, y);
    r.joints.push_back(name);
    for (int q = 0; q < kc; ++q)
      if (w(q) > 1e-6) r.vertex.push_back(cand[static_cast<std::size_t>(q)]), r.weight.push_back(w(q));
    r.offsets.push_back(static_cast<int>(r.weight.size()));
  }
  return r;
}

std::string regressor_csv(const JointRegressor& r) {
  std::string out = "joint,vertex,weight\n";
  char line[256];
  for (std::size_t j = 0; j < r.joints.size(); ++j)
    for (int k = r.offsets[j]; k < r.offsets[j + 1]; ++k) {
      std::snprintf(line, sizeof line, "%s,%d,%.9f\n", r.joints[j].c_str(), r.vertex[static_cast<std::size_t>(k)], r.weight[static_cast<std::size_t>(k)]);
      out += line;
    }
  return out;
}

JointRegressor parse_regressor_csv(std::string_view csv, std::string_view source, int vertex_count) {
  JointRegressor r;
  r.vertex_count = vertex_count;
  r.offsets.push_back(0);
  bool header = true;
  for_each_line(csv, [&](std::string_view line, int number) {
    if (line.empty() || line[0] == '#') return;
    if (header) {
      header = false;
      if (line != "joint,vertex,weight") throw_input(std::string(source) + ":" + std::to_string(number) + ": expected the header joint,vertex,weight");
      return;
    }
    const auto c1 = line.find(','), c2 = line.find(',', c1 == std::string_view::npos ? 0 : c1 + 1);
    if (c1 == std::string_view::npos || c2 == std::string_view::npos)
      throw_input(std::string(source) + ":" + std::to_string(number) + ": expected joint,vertex,weight");
    const std::string name(line.substr(0, c1));
    int v = 0;
    double w = 0;
    try {
      std::size_t used = 0;
      v = std::stoi(std::string(line.substr(c1 + 1, c2 - c1 - 1)), &used);
      w = std::stod(std::string(line.substr(c2 + 1)));
    } catch (const std::exception&) {
      throw_input(std::string(source) + ":" + std::to_string(number) + ": a bad vertex or weight");
    }
    if (v < 0 || v >= vertex_count || !(w >= 0))
      throw_input(std::string(source) + ":" + std::to_string(number) + ": vertex " + std::to_string(v) + " or weight out of range");
    if (r.joints.empty() || r.joints.back() != name) {
      if (std::find(r.joints.begin(), r.joints.end(), name) != r.joints.end())
        throw_input(std::string(source) + ":" + std::to_string(number) + ": the joint '" + name + "' appears in two places");
      if (!r.joints.empty()) r.offsets.push_back(static_cast<int>(r.weight.size()));
      r.joints.push_back(name);
    }
    r.vertex.push_back(v);
    r.weight.push_back(w);
  });
  if (!r.joints.empty()) r.offsets.push_back(static_cast<int>(r.weight.size()));
  return r;
}

const JointRegressor& default_joint_regressor() {
  static const JointRegressor r = parse_regressor_csv(embedded::joint_regressor_csv(), "data/joint_regressor.csv", 13380);
  return r;
}

}  // namespace bodyspace::transfer
