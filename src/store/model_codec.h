// A shape model's bytes in the database (models.data): "BSM1", then little-endian uint32
// dimension d, component count k and training count, float64 total variance, d float64 mean
// coordinates, k float64 variances, and d x k float32 components, column by column (1e-7
// relative is far below any shape detail, and it halves the blob).
#pragma once
#include <string>
#include <string_view>

#include "body/shape_model.h"

namespace bodyspace::store {

std::string encode_model(const body::ShapeModel& m);

/// \throw Error(database) naming `what` for bytes that are not a model, are truncated, or whose
///        size does not match their dimensions.
body::ShapeModel decode_model(std::string_view bytes, const std::string& what);

}  // namespace bodyspace::store
