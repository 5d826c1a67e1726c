#include "query/database_conditions.h"

#include "query/feature_values.h"
#include "query/selection.h"

namespace bodyspace::query {

std::vector<std::int64_t> DatabaseConditions::fit_ids_where(const std::string& condition) const {
  return select_fit_ids(database_, condition);
}

Eigen::MatrixXd DatabaseConditions::features_of_people(const store::StoredModel& model, const app::People& people) const {
  return query::features_of_people(database_, model, people);
}

}  // namespace bodyspace::query
