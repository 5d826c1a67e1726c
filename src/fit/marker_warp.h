// A thin-plate spline through the markers: a smooth warp of space that takes each
// template landmark onto its marker. The paper's smoothness term interpolates the markers
// harmonically, which on a surface makes a narrow spike at each marker and leaves the
// skin between them where the initial similarity put it (on the legs 2 cm from the truth,
// measured). Warping the template by the spline first and fitting the paper's energy to
// the warped template puts the skin between the markers where the markers imply it.
#pragma once
#include <Eigen/Core>

#include "mesh/mesh.h"

namespace bodyspace::fit {

class ThinPlateWarp {
 public:
  /// Fits f with f(from_k) ~ to_k: the biharmonic kernel |x - c| of 3-D, plus an affine part.
  /// `smoothing` (in the points' units) trades exact interpolation for smoothness under
  /// noisy markers (0: interpolate exactly).
  /// \throw Error(input) when fewer than 4 points are given or they lie in a plane.
  ThinPlateWarp(const mesh::Points& from, const mesh::Points& to, double smoothing);

  /// f at each row of `points`.
  mesh::Points apply(const mesh::Points& points) const;

 private:
  mesh::Points centres_;
  Eigen::MatrixXd kernel_weights_;  // centres x 3
  Eigen::Matrix<double, 4, 3> affine_;
};

}  // namespace bodyspace::fit
