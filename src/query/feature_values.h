// A model's features are SQL expressions over subject columns (height_m, cbrt(weight_kg),
// ...). To condition on features, or to edit by them, bodyspace evaluates those expressions
// with SQLite itself on the values a user names, so that any expression CREATE MODEL took
// works the same way here.
#pragma once
#include <map>
#include <string>

#include <Eigen/Core>

#include "app/populate.h"
#include "store/models.h"

namespace bodyspace::query {

/// The model's features at these column values (`height_m => 1.70`, ...).
/// \throw Error(usage) naming `function`, the model and the columns its features need.
Eigen::VectorXd features_at(const store::Connection& db, const store::StoredModel& m, const std::map<std::string, double>& columns,
                            const std::string& function);

/// The subject's features now, and after adding `changes` to its columns of the bodies view.
struct FeatureChange {
  Eigen::VectorXd before, after;
};
FeatureChange features_changed(const store::Connection& db, const store::StoredModel& m, const std::string& subject,
                               const std::map<std::string, double>& changes, const std::string& function);

/// The model's features at each person of a CSV (populate's conditioning), evaluated by
/// SQLite with the query functions (cbrt, ...) on a read-only connection to `database`.
/// \throw Error(usage) naming the file when its columns cannot give a feature; Error(input)
/// naming the file and line where a feature is NULL.
Eigen::MatrixXd features_of_people(const std::filesystem::path& database, const store::StoredModel& m, const app::People& people);

}  // namespace bodyspace::query
