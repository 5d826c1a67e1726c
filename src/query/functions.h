// The query language's scalar and aggregate functions on bodies, registered on a connection:
// stature, surface_area, volume, weight_estimate, measure (circumference), distance, morph,
// pca_weight, vertex_count, mean_mesh; cbrt; and _named_args, the carrier of `name => value`.
#pragma once

struct sqlite3;

namespace bodyspace::query {

class BodyContext;

/// \pre `context` outlives the connection's use of the functions.
void register_functions(sqlite3* db, BodyContext& context);

}  // namespace bodyspace::query
