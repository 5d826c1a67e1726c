// Shaded pictures of bodies: an orthographic z-buffered rasteriser with smooth (Gouraud
// normal) Lambert shading, for looking at what the pipeline makes.
#pragma once
#include <vector>

#include <Eigen/Core>

#include "mesh/mesh.h"
#include "common/image.h"

namespace bodyspace::render {

enum class View { front, side, back };

/// A line drawn over a body (a measurement's path): visible where it is not behind the skin,
/// or everywhere (`on_top`: a caliper's line through the body, a profile on its midline).
struct Overlay {
  std::vector<Eigen::Vector3d> points;
  Rgb color = {200, 30, 30};
  bool on_top = false;
};

struct ViewOptions {
  int height = 600;                 ///< pixels; the width follows from the bodies shown
  std::vector<View> views = {View::front, View::side};  ///< one column per view, per body
  Rgb background = {255, 255, 255};
  Rgb color = {205, 170, 150};      ///< skin-like base colour
  double scale_height_m = 0;        ///< the height that fills 90 % of the picture (0: the tallest body shown)
};

/// Renders each body (positions in the shared triangles' topology) once per view, side by
/// side, all at the same scale, feet on a common floor line.
/// \throw Error(usage) when there is no body or a body's row count differs from the others.
/// `colors`, when given, holds per-vertex colours for each body (empty entries: the base colour);
/// `overlays`, lines to draw over each body.
Image render_bodies(const std::vector<mesh::Points>& bodies, const mesh::Triangles& triangles,
                    const ViewOptions& options = {}, const std::vector<mesh::Colors>& colors = {},
                    const std::vector<std::vector<Overlay>>& overlays = {});

/// The same in rows of `columns` bodies (each body in all its views), rows stacked top to
/// bottom, all at one scale; columns <= 0 puts every body in one row.
Image render_grid(const std::vector<mesh::Points>& bodies, const mesh::Triangles& triangles, int columns, const ViewOptions& options = {},
                  const std::vector<mesh::Colors>& colors = {});

}  // namespace bodyspace::render
