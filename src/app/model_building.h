// The application layer's model building: a PCA model with its feature map, made from members
// and stored with how it was made, in one transaction. `bodyspace model build` and CREATE MODEL
// both end here; they differ only in how they choose the members (a --where condition, or a
// query's rows).
#pragma once
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "model/shape_model.h"
#include "store/sqlite.h"

namespace bodyspace::app {

/// What to build, as the user asked it; recorded with the model (models.options).
struct ModelSpec {
  std::string name;
  std::string selection;              ///< the members' description as the user gave it (stored)
  std::optional<int> components;      ///< how many to keep; else the fewest that keep `variance`
  std::optional<double> variance;     ///< share of the variance to keep (default 0.95)
  std::vector<std::string> features;  ///< the feature map's names, in the order of ModelMembers::features' columns
  enum class IfExists { fail, replace, keep };
  IfExists if_exists = IfExists::fail;

  /// {"components": k | "variance": f, "features": [...]}: what models.options records.
  std::string options_json() const;
  /// "12 components" or "the fewest components that keep 95.0 % of the variance".
  std::string pca_description() const;
};

/// The members: bodies of one template, rows of `bodies`, and their feature values (one
/// column a feature of the spec, in its order).
struct ModelMembers {
  std::int64_t template_id = 0;
  std::vector<std::int64_t> fit_ids;  ///< empty when the bodies are not stored fits
  model::BodyMatrix bodies;           ///< consumed: the PCA centres it in place
  Eigen::MatrixXd features;
};

struct BuiltModel {
  bool stored = false;  ///< false: a model of that name existed and IfExists::keep kept it
  Eigen::Index bodies = 0;
  int components = 0;
  double variance_explained = 0;   ///< share of the total variance the components keep
  std::vector<double> feature_r2;  ///< per feature
  double seconds = 0;
};

/// Builds the model and stores it on `writer` in one transaction (replacing a model of that
/// name when the spec says so). \throw Error(usage) for a name that exists (IfExists::fail),
/// too few bodies, too many components, features that explain nothing; Error(database) when
/// the database refuses.
BuiltModel build_model(store::Connection& writer, const ModelSpec& spec, ModelMembers members);

/// Whether a model of that name is stored.
bool model_exists(const store::Connection& db, const std::string& name);

}  // namespace bodyspace::app
