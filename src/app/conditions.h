// What the use cases need from the query language, which sits above app/: a user's condition
// over the bodies view, and a model's features (SQL expressions such as cbrt(weight_kg)) at a
// CSV's rows, each evaluated by SQLite on a read-only connection, so that no text of the user's
// reaches a connection that writes. query::DatabaseConditions implements it; the CLI (and any
// other front end) hands one to the use case, which does the rest.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "store/models.h"

namespace bodyspace::app {

struct People;

class Conditions {
 public:
  virtual ~Conditions() = default;
  /// The fit ids of the bodies (each subject's latest fit) for which `condition` holds, in
  /// subject order; every body when it is empty. \throw Error(query) for a condition SQLite
  /// refuses or one that tries to write.
  virtual std::vector<std::int64_t> fit_ids_where(const std::string& condition) const = 0;
  /// The model's features at each person (one row a person). \throw Error(usage) naming the
  /// file when its columns cannot give a feature; Error(input) naming its line where one is NULL.
  virtual Eigen::MatrixXd features_of_people(const store::StoredModel& model, const People& people) const = 0;
};

}  // namespace bodyspace::app
