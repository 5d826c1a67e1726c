// Shape models in the database: built from a selection of the `bodies` view, stored with
// the selection, their members (fit ids) and their feature map.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "body/features.h"
#include "body/shape_model.h"
#include "store/catalogue.h"
#include "store/sqlite.h"

namespace bodyspace::store {

/// The SQL that reads a feature's subject column (`column` of subjects, or the free
/// attribute of that name) from the subjects table aliased `alias`. Only names of letters,
/// digits and '_' pass, so no user text becomes SQL here.
/// \throw Error(usage) for any other name.
std::string feature_sql(const Connection& db, const std::string& column, const std::string& alias);

/// The fits a selection names, with their subjects' features.
struct Selection {
  std::vector<std::int64_t> fit_ids;
  std::vector<std::string> subjects;
  std::int64_t template_id = 0;
  Eigen::MatrixXd features;  ///< rows x features (values as feature_value gives them)
};

/// Checks that these fits exist and share a template, and reads the named features of each
/// subject, in this order. The bodies themselves are read in blocks as a model needs them
/// (app/member_bodies.h). The ids are bound as data: choosing the fits by a condition is the
/// query engine's work (query/selection.h).
/// \throw Error(usage) when the selection is empty, spans several templates, or a feature is
/// missing for some rows (they are named); Error(database) for ids that are not there.
Selection read_selection(const Connection& db, const std::vector<std::int64_t>& fit_ids, const std::vector<std::string>& features);

struct StoredModel {
  std::int64_t id = 0;
  std::string name, selection, created_at;
  std::string options_json = "{}";  ///< how it was built (components, variance, features), a JSON object
  std::int64_t template_id = 0;
  std::vector<std::int64_t> members;
  body::ShapeModel model;
  std::optional<body::FeatureMap> features;
};

/// \throw Error(database) when a model of that name exists.
std::int64_t save_model(Connection& db, StoredModel& m);
/// \throw Error(usage) naming the model when there is none.
StoredModel load_model(const Connection& db, const std::string& name);
struct ModelSummary {
  std::string name, selection, created_at;
  std::int64_t components = 0, members = 0, bytes = 0;
};
std::vector<ModelSummary> list_models(const Connection& db);
/// \throw Error(usage) naming the model when there is none.
void drop_model(Connection& db, const std::string& name);

/// Whether a model of that name is stored.
bool model_exists(const Connection& db, const std::string& name);

}  // namespace bodyspace::store
