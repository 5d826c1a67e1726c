// The application layer's model building: a PCA model with its feature map, made from members
// and stored with how it was made, in one transaction. `bodyspace model build`
// (build_model_where), CREATE MODEL and the Python module all end in build_model; they differ
// only in how they choose the members (a --where condition, or a query's rows).
#pragma once
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "app/conditions.h"
#include "model/body_source.h"
#include "model/pca.h"
#include "model/shape_model.h"
#include "store/fit_screening.h"
#include "store/sqlite.h"

namespace bodyspace::app {

/// What to build, as the user asked it; recorded with the model (models.options).
struct ModelSpec {
  std::string name;
  std::string selection;              ///< the members' description as the user gave it (stored)
  std::optional<int> components;      ///< how many to keep; else the fewest that keep `variance`
  std::optional<double> variance;     ///< share of the variance to keep (default 0.95)
  std::vector<std::string> features;  ///< the feature map's names, in the order of ModelMembers::features' columns
  /// unposed: each member is unposed to the template's rest pose by its estimated pose
  /// first, so that the components describe identity rather than stance (the default);
  /// as_fitted: the bodies as they were fitted (the paper's model).
  enum class Pose { unposed, as_fitted };
  Pose pose = Pose::unposed;
  enum class IfExists { fail, replace, keep };
  IfExists if_exists = IfExists::fail;
  /// How the PCA runs (model::PcaOptions: the method, the randomized method's oversampling,
  /// power iterations and seed); its component count comes from `components` / `variance`.
  model::PcaMethod pca_method = model::PcaMethod::automatic;
  int oversampling = 10, power_iterations = 3;
  std::uint64_t seed = 1;
  bool progress = false;  ///< show the passes over the bodies on a terminal

  /// {"components": k | "variance": f, "features": [...], "pose": "unposed" | "as fitted"}: what
  /// models.options records (with "components_chosen_by" when the count came from the rule below,
  /// and "pca": the method that ran, with its settings).
  std::string options_json() const;
  /// "12 components", "the fewest components that keep 95.0 % of the variance", or the
  /// generalisation rule's description.
  std::string pca_description() const;
  /// The PCA's options: the component count or variance share and the method's settings.
  model::PcaOptions pca_options() const;
  /// "unposed to the template's rest pose" or "as fitted".
  std::string pose_description() const;
};

/// The members: bodies of one template and their feature values (one column a feature of the
/// spec, in its order). Stored fits are read by id, block by block, as the PCA needs them; a
/// query's mesh values are held as their payloads (app/member_bodies.h).
struct ModelMembers {
  std::int64_t template_id = 0;
  std::vector<std::int64_t> fit_ids;  ///< one a member; empty when the bodies are not stored fits
  std::vector<std::string> payloads;  ///< empty: the bodies are the fits of fit_ids
  std::vector<char> raw;              ///< per payload: raw float64 positions rather than the codec's bytes
  Eigen::MatrixXd features;
  Eigen::Index count() const { return static_cast<Eigen::Index>(payloads.empty() ? fit_ids.size() : payloads.size()); }
};

/// The default component count when neither a count nor a variance share is asked for: the
/// smallest k whose leave-one-out generalisation error (model::evaluate_model, on up to 200 of
/// the bodies, k up to min(m - 2, 60)) is within 1 mm or 5 % (the larger) of the lowest error
/// reached: beyond it a component gains less than a millimetre of fit to a new person. Stature in
/// metres dominates the variance, so a variance share keeps too few components (2 of 145
/// people at 95 %); generalisation error measures what a new person's fit needs.
struct ComponentChoice {
  int components = 0;
  double error_mm = 0, best_error_mm = 0;
  int best_at = 0;
  std::string description() const;
};
ComponentChoice choose_components(const model::BodySource& bodies);

struct BuiltModel {
  bool stored = false;  ///< false: a model of that name existed and IfExists::keep kept it
  Eigen::Index bodies = 0;
  int components = 0;
  double variance_explained = 0;   ///< share of the total variance the components keep
  std::vector<double> feature_r2;  ///< per feature
  std::optional<ComponentChoice> chosen;  ///< when the component count came from the rule
  model::PcaMethod method = model::PcaMethod::gram;  ///< the PCA method that ran
  std::string method_description;  ///< model::describe_pca_method of it
  int poses_estimated = 0;         ///< members whose pose was estimated now (none was stored)
  double seconds = 0;
};

/// Builds the model and stores it on `writer` in one transaction (replacing a model of that
/// name when the spec says so). \throw Error(usage) for a name that exists (IfExists::fail),
/// too few bodies, too many components, features that explain nothing; Error(database) when
/// the database refuses.
BuiltModel build_model(store::Connection& writer, const ModelSpec& spec, ModelMembers members);

/// `bodyspace model build`'s use case: the bodies for which `where` holds (every body when it
/// is empty), without the damaged fits (app/sound_fits.h: they go to `skipped` when
/// `skip_damaged`, else they stop the build), their features read from the database, built and
/// stored by build_model. CREATE MODEL chooses its members by its query and calls build_model.
BuiltModel build_model_where(store::Connection& writer, const Conditions& conditions, const std::string& where, const ModelSpec& spec,
                             bool skip_damaged, std::vector<store::DamagedFit>& skipped);

/// Whether a model's recorded options say its bodies were unposed (models built before
/// pose-normalised models, and unreadable options, are "as fitted").
bool options_unposed(const std::string& options_json);
/// The same in words (ModelSpec::pose_description).
std::string model_pose_description(const std::string& options_json);
/// The PCA method a model's recorded options name, in words ("exact (Gram)" for models made
/// before the choice was recorded).
std::string model_pca_description(const std::string& options_json);

}  // namespace bodyspace::app
