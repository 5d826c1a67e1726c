// A model's evaluation as a picture: compactness, generalisation (mm) and specificity (mm)
// against the number of components, three panels left to right.
#pragma once
#include "common/image.h"
#include "model/evaluation.h"

namespace bodyspace::render {
Image plot_evaluation(const model::Evaluation& e);
}  // namespace bodyspace::render
