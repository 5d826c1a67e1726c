#include "body/macro.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "common/errors.h"

namespace bodyspace::body {
namespace {
void check_unit(double v, const char* name) {
  if (!(v >= 0.0 && v <= 1.0)) throw_usage(std::string("macro parameter '") + name + "' must lie in [0,1], got " + std::to_string(v));
}
}  // namespace

void MacroParameters::validate() const {
  check_unit(gender, "gender");
  check_unit(age, "age");
  check_unit(muscle, "muscle");
  check_unit(weight, "weight");
  check_unit(height, "height");
  check_unit(proportions, "proportions");
  check_unit(african, "african");
  check_unit(asian, "asian");
  check_unit(caucasian, "caucasian");
  if (std::abs(african + asian + caucasian - 1.0) > 1e-6)
    throw_usage("ethnic shares african + asian + caucasian must sum to 1, got " + std::to_string(african + asian + caucasian));
}

double age_years_from_parameter(double a) { return a < 0.5 ? 1.0 + 48.0 * a : 25.0 + 130.0 * (a - 0.5); }

double age_parameter_from_years(double years) {
  if (!(years >= 1.0 && years <= 90.0)) throw_usage("age must lie in [1, 90] years, got " + std::to_string(years));
  return years < 25.0 ? (years - 1.0) / 48.0 : 0.5 + (years - 25.0) / 130.0;
}

std::map<std::string, double, std::less<>> macro_factors(const MacroParameters& p) {
  std::map<std::string, double, std::less<>> f;
  f["male"] = p.gender;
  f["female"] = 1.0 - p.gender;
  const double a = p.age;
  if (a < 0.5) {
    f["old"] = 0.0;
    f["baby"] = std::max(0.0, 1.0 - 5.333 * a);
    f["young"] = std::max(0.0, 3.2 * (a - 0.1875));
    f["child"] = std::max(0.0, std::min(1.0, 5.333 * a) - f["young"]);
  } else {
    f["baby"] = 0.0;
    f["child"] = 0.0;
    f["old"] = 2.0 * a - 1.0;
    f["young"] = 1.0 - f["old"];
  }
  auto three = [&](double v, const std::string& what) {
    f["max" + what] = std::max(0.0, 2.0 * v - 1.0);
    f["min" + what] = std::max(0.0, 1.0 - 2.0 * v);
    f["average" + what] = 1.0 - f["max" + what] - f["min" + what];
  };
  three(p.muscle, "muscle");
  three(p.weight, "weight");
  f["maxheight"] = std::max(0.0, 2.0 * p.height - 1.0);
  f["minheight"] = std::max(0.0, 1.0 - 2.0 * p.height);
  f["idealproportions"] = std::max(0.0, 2.0 * p.proportions - 1.0);
  f["uncommonproportions"] = std::max(0.0, 1.0 - 2.0 * p.proportions);
  f["african"] = p.african;
  f["asian"] = p.asian;
  f["caucasian"] = p.caucasian;
  return f;
}

double macro_target_weight(std::string_view stem, const std::map<std::string, double, std::less<>>& factors) {
  double w = 1.0;
  size_t start = 0;
  while (start <= stem.size()) {
    size_t end = stem.find('-', start);
    if (end == std::string_view::npos) end = stem.size();
    const std::string_view token = stem.substr(start, end - start);
    start = end + 1;
    if (token == "universal") continue;  // the shared (non-ethnic) macro set
    const auto it = factors.find(token);
    if (it == factors.end())
      throw_data("macro target '" + std::string(stem) + "' has a name token '" + std::string(token) +
                 "' that is no macro factor");
    w *= it->second;
  }
  return w;
}

std::vector<std::string> list_macro_targets(const std::string& targets_dir) {
  namespace fs = std::filesystem;
  const fs::path root = fs::path(targets_dir) / "macrodetails";
  std::vector<std::string> out;
  for (const char* sub : {"", "height", "proportions"}) {
    const fs::path dir = root / sub;
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) throw_data("macro target folder not found: " + dir.string());
    for (const auto& entry : fs::directory_iterator(dir)) {
      if (!entry.is_regular_file() || entry.path().extension() != ".target") continue;
      out.push_back(fs::relative(entry.path(), targets_dir).generic_string());
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<WeightedTarget> weigh_macro_targets(const std::vector<std::string>& files, const MacroParameters& p) {
  p.validate();
  const auto factors = macro_factors(p);
  std::vector<WeightedTarget> out;
  for (const std::string& file : files) {
    const std::string stem = std::filesystem::path(file).stem().string();
    const double w = macro_target_weight(stem, factors);
    if (w != 0.0) out.push_back({file, w});
  }
  return out;
}

}  // namespace bodyspace::body
