// measurements(mesh): the whole measurement set of one body as rows (name, value in metres,
// kind, standard, description), for `SELECT * FROM measurements((SELECT mesh FROM bodies
// WHERE subject = 'S1'))` and joins with other bodies.
#pragma once
#include <memory>

#include "query/table_function.h"

namespace bodyspace::query {

class BodyContext;

std::unique_ptr<TableFunction> make_measurements_table(BodyContext& context);

}  // namespace bodyspace::query
