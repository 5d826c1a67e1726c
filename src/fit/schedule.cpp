#include "fit/schedule.h"

#include <nlohmann/json.hpp>

#include "common/errors.h"
#include "common/file_util.h"

namespace bodyspace::fit {

Schedule Schedule::paper() {
  Schedule s;
  s.stages = {{Resolution::low, 0, 1, 10, 30}, {Resolution::low, 1, 1, 10, 30},
              {Resolution::high, 1, 1, 10, 30}, {Resolution::high, 10, 1, 1, 30}};
  return s;
}

void Schedule::validate(const std::string& source) const {
  if (stages.empty()) throw_input(source + ": the schedule has no stages");
  for (size_t i = 0; i < stages.size(); ++i) {
    const Stage& st = stages[i];
    const std::string at = source + ": stage " + std::to_string(i) + ": ";
    if (!(st.alpha >= 0) || !(st.beta >= 0) || !(st.gamma >= 0)) throw_input(at + "alpha, beta and gamma must be >= 0");
    if (!(st.beta > 0)) throw_input(at + "beta must be > 0 (the smoothness term keeps the problem well posed)");
    if (st.max_iterations < 1 || st.max_iterations > 10000) throw_input(at + "max_iterations must be in [1, 10000]");
    if (i > 0 && stages[i - 1].resolution == Resolution::high && st.resolution == Resolution::low)
      throw_input(at + "low-resolution stages must come before high-resolution ones");
  }
  if (low_resolution_vertices < 100) throw_input(source + ": low_resolution_vertices must be >= 100");
}

Schedule Schedule::read(const std::filesystem::path& path) {
  const std::string src = path.string();
  Schedule s;
  try {
    const auto j = nlohmann::json::parse(read_file(path));
    s.low_resolution_vertices = j.value("low_resolution_vertices", s.low_resolution_vertices);
    s.scan_smoothing_iterations = j.value("scan_smoothing_iterations", s.scan_smoothing_iterations);
    for (const auto& st : j.at("stages")) {
      Stage stage;
      const std::string res = st.at("resolution").get<std::string>();
      if (res != "low" && res != "high") throw_input(src + ": resolution must be \"low\" or \"high\", not \"" + res + "\"");
      stage.resolution = res == "low" ? Resolution::low : Resolution::high;
      stage.alpha = st.at("alpha").get<double>();
      stage.beta = st.at("beta").get<double>();
      stage.gamma = st.at("gamma").get<double>();
      stage.max_iterations = st.value("max_iterations", stage.max_iterations);
      s.stages.push_back(stage);
    }
  } catch (const nlohmann::json::exception& e) {
    throw_input(src + ": malformed schedule: " + e.what());
  }
  s.validate(src);
  return s;
}

}  // namespace bodyspace::fit
