#include "match/sampling.h"

#include "common/random.h"

namespace bodyspace::match {

Eigen::VectorXd vertex_areas(const mesh::Points& p, const mesh::Triangles& t) {
  Eigen::VectorXd a = Eigen::VectorXd::Zero(p.rows());
  for (Eigen::Index f = 0; f < t.rows(); ++f) {
    const Eigen::Vector3d x = p.row(t(f, 0)), y = p.row(t(f, 1)), z = p.row(t(f, 2));
    const double area = 0.5 * (y - x).cross(z - x).norm() / 3;
    for (int k = 0; k < 3; ++k) a(t(f, k)) += area;
  }
  return a;
}

std::vector<int> weighted_samples(const Eigen::VectorXd& weight, int count, std::uint64_t seed) {
  std::vector<int> out;
  const double total = weight.sum();
  if (!(total > 0) || count <= 0) return out;
  Random rng(seed);
  const double step = total / count;
  double next = rng.uniform() * step, acc = 0;
  for (Eigen::Index v = 0; v < weight.size(); ++v) {
    acc += weight(v);
    if (acc > next) {
      out.push_back(static_cast<int>(v));
      while (next < acc) next += step;
    }
  }
  return out;
}

}  // namespace bodyspace::match
