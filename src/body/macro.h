// MakeHuman's macro parameters (gender, age, muscle, weight, height, proportions, ethnic
// shares) and the weights they give the macro targets, as ../shared/data/makehuman/README.md
// restates them.
#pragma once
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace bodyspace::body {

struct MacroParameters {
  double gender = 0.5;       ///< 0 female, 1 male
  double age = 0.5;          ///< 0 -> 1 year, 0.1875 -> 10, 0.5 -> 25, 1 -> 90 years
  double muscle = 0.5;
  double weight = 0.5;
  double height = 0.5;
  double proportions = 0.5;
  double african = 1.0 / 3;  ///< the three ethnic shares sum to 1
  double asian = 1.0 / 3;
  double caucasian = 1.0 / 3;

  /// \throw Error(usage) naming the field when a value is outside [0,1] or the ethnic
  ///        shares do not sum to 1 (within 1e-6).
  void validate() const;
};

/// Age parameter <-> years (MakeHuman's piecewise-linear map).
double age_years_from_parameter(double age);
double age_parameter_from_years(double years);

/// The per-category factors, by the token that names them in target file names
/// ("female", "young", "maxmuscle", "minheight", "idealproportions", "asian", ...).
std::map<std::string, double, std::less<>> macro_factors(const MacroParameters& p);

/// The weight of a macro target: the product of the factors named by the `-`-separated
/// tokens of its file stem ("universal" names the shared, non-ethnic set and is no factor;
/// any other unknown token is an error).
/// \throw Error(data) naming the stem and the token it does not know.
double macro_target_weight(std::string_view stem, const std::map<std::string, double, std::less<>>& factors);

/// A macro target file (relative to the targets/ folder) and its weight.
struct WeightedTarget {
  std::string path;
  double weight = 0;
};

/// The macro target files (universal, ethnic, height, proportions) under
/// `targets_dir/macrodetails`, as paths relative to `targets_dir`, sorted.
/// \throw Error(data) when a folder is missing.
std::vector<std::string> list_macro_targets(const std::string& targets_dir);

/// The macro targets of `files` with non-zero weight for `p`, in the order given.
/// \throw Error(usage) for invalid parameters; Error(data) for a file name with an unknown token.
std::vector<WeightedTarget> weigh_macro_targets(const std::vector<std::string>& files, const MacroParameters& p);

}  // namespace bodyspace::body
