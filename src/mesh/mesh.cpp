#include "mesh/mesh.h"

#include <cmath>

#include "common/errors.h"

namespace bodyspace::mesh {

void Mesh::validate(std::string_view source) const {
  const std::string src(source);
  const Eigen::Index n = positions.rows();
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!std::isfinite(positions(i, 0)) || !std::isfinite(positions(i, 1)) ||
        !std::isfinite(positions(i, 2)))
      throw_input(src + ": vertex " + std::to_string(i) + " has a coordinate that is not finite");
  }
  for (Eigen::Index f = 0; f < triangles.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int v = triangles(f, k);
      if (v < 0 || v >= n)
        throw_input(src + ": face " + std::to_string(f) + " refers to vertex " + std::to_string(v) +
                    " but there are only " + std::to_string(n) + " vertices");
    }
  }
  auto check_rows = [&](Eigen::Index rows, const char* what) {
    if (rows != 0 && rows != n)
      throw_input(src + ": " + what + " has " + std::to_string(rows) + " rows for " +
                  std::to_string(n) + " vertices");
  };
  check_rows(normals.rows(), "normals");
  check_rows(confidence.size(), "confidence");
  check_rows(colors.rows(), "colours");
  check_rows(uvs.rows(), "uvs");
}

}  // namespace bodyspace::mesh
