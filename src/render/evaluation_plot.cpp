#include "render/evaluation_plot.h"

#include "render/plot.h"

namespace bodyspace::render {

Image plot_evaluation(const model::Evaluation& e) {
  std::vector<double> k(e.k.begin(), e.k.end());
  auto band = [&](const std::vector<double>& mean, const std::vector<double>& sd, Rgb c) {
    std::vector<Series> out{{k, mean, c}};
    std::vector<double> lo, hi;
    for (size_t i = 0; i < mean.size(); ++i) lo.push_back(mean[i] - sd[i]), hi.push_back(mean[i] + sd[i]);
    const Rgb light{static_cast<std::uint8_t>((c.r + 510) / 3), static_cast<std::uint8_t>((c.g + 510) / 3),
                    static_cast<std::uint8_t>((c.b + 510) / 3)};
    out.push_back({k, lo, light});
    out.push_back({k, hi, light});
    return out;
  };
  Panel compactness{{{k, e.compactness, {30, 90, 200}}}, true};
  Panel generalisation{band(e.generalisation_mm, e.generalisation_sd_mm, {200, 60, 40}), true};
  Panel specificity{band(e.specificity_mm, e.specificity_sd_mm, {40, 150, 60}), true};
  return plot_panels({compactness, generalisation, specificity});
}

}  // namespace bodyspace::render
