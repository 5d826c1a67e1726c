// app::Conditions over a database file: conditions and feature expressions run through the
// query engine's read-only session (query/selection.h, query/feature_values.h).
#pragma once
#include <filesystem>

#include "app/conditions.h"

namespace bodyspace::query {

class DatabaseConditions final : public app::Conditions {
 public:
  explicit DatabaseConditions(std::filesystem::path database) : database_(std::move(database)) {}
  std::vector<std::int64_t> fit_ids_where(const std::string& condition) const override;
  Eigen::MatrixXd features_of_people(const store::StoredModel& model, const app::People& people) const override;

 private:
  std::filesystem::path database_;
};

}  // namespace bodyspace::query
