// The table functions over models: synthesize (random or with given features), edit (a
// subject by delta-features), fit_markers, fit_scan (markerless), components.
#pragma once
#include <memory>
#include <vector>

#include "query/table_function.h"

namespace bodyspace::query {

class BodyContext;

std::vector<std::unique_ptr<TableFunction>> make_model_tables(BodyContext& context);

}  // namespace bodyspace::query
