// Pictures of numbers on bodies: per-vertex errors (a fitted body against its truth) as a
// colour map with a colour bar, and the model-mode sheet (a model's mean body and +/- k
// standard deviations along its first components).
#pragma once
#include <Eigen/Core>

#include "common/image.h"
#include "model/shape_model.h"
#include "render/shaded_view.h"

namespace bodyspace::render {

/// Colours for values from 0 (dark blue) through green and yellow to `max` and beyond (red).
mesh::Colors value_colors(const Eigen::VectorXd& values, double max);

/// The picture with a vertical colour bar on its right: 0 at the bottom, `max` at the top,
/// tick values in `max`'s units.
Image with_colour_bar(const Image& picture, double max);

/// Per-vertex distance (mm) of `body` from `truth` (same topology), drawn as a heat map in
/// the given views, with a colour bar to `max_mm`. \throw Error(usage) when counts differ.
Image error_heat_map(const mesh::Points& body, const mesh::Points& truth, const mesh::Triangles& triangles, double max_mm,
                     const ViewOptions& options = {});

/// Rows of (mean - k sigma, mean, mean + k sigma), front view, one row a component.
Image model_sheet(const body::ShapeModel& m, const mesh::Triangles& triangles, int components = 5, double k = 3, int row_height = 300);

}  // namespace bodyspace::render
