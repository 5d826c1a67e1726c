// Bodies decoded into the rows of one matrix, on every core: what model building reads its
// members with, whether they come from stored fits (`bodyspace model build`) or from a query's
// mesh values (CREATE MODEL).
#pragma once
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "body/shape_model.h"
#include "store/body_codec.h"

namespace bodyspace::store {

/// One row's stored form: a fit blob in the codec's format, or raw float64 positions (3n of
/// them, x y z a vertex, host order as a mesh value holds them).
struct BodyBytes {
  std::string_view bytes;
  bool raw_positions = false;
};

/// out.row(i) = the body of rows[i] (out is resized to rows.size() x 3n). The views must stay
/// valid during the call. \throw the codec's Error(database) naming what(i) for a row that
/// does not decode; Error(usage) naming it for raw positions of the wrong size.
void decode_bodies(const BodyCodec& codec, const std::vector<BodyBytes>& rows, body::BodyMatrix& out,
                   const std::function<std::string(std::size_t)>& what);

}  // namespace bodyspace::store
