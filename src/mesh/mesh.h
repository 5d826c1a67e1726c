// The project's triangle mesh: vertex positions and triangles plus the optional per-vertex
// properties the pipeline needs (normals, confidence, colour, UVs).
//
// Storage is plain row-major Eigen arrays so that hot paths (closest points, sparse solves,
// PCA) can map positions without copying. Connectivity-heavy algorithms (decimation) build
// an OpenMesh half-edge mesh from it internally; OpenMesh types never appear in this header.
#pragma once
#include <cstdint>
#include <string>
#include <string_view>

#include <Eigen/Core>

namespace bodyspace::mesh {

using Points = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using Triangles = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;
using Uvs = Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>;
using Colors = Eigen::Matrix<std::uint8_t, Eigen::Dynamic, 3, Eigen::RowMajor>;

struct Mesh {
  Points positions;             ///< n x 3, metres
  Triangles triangles;          ///< f x 3, 0-based vertex ids, counter-clockwise seen from outside
  Points normals;               ///< empty or n x 3 unit normals
  Eigen::VectorXf confidence;   ///< empty or n values in [0,1] (PLY `quality`/`confidence`)
  Colors colors;                ///< empty or n x 3 RGB
  Uvs uvs;                      ///< empty or n x 2 texture coordinates

  int vertex_count() const { return static_cast<int>(positions.rows()); }
  int triangle_count() const { return static_cast<int>(triangles.rows()); }
  bool has_normals() const { return normals.rows() > 0; }
  bool has_confidence() const { return confidence.size() > 0; }
  bool has_colors() const { return colors.rows() > 0; }
  bool has_uvs() const { return uvs.rows() > 0; }

  /// Checks that every triangle index is in range, every coordinate is finite and every
  /// optional property has one row per vertex.
  /// \throw Error(input) whose message starts with `source` and names the bad element.
  void validate(std::string_view source) const;
};

}  // namespace bodyspace::mesh
