#include "app/measured_features.h"

#include <cmath>

#include "anthropometry/definitions.h"
#include "common/errors.h"
#include "common/table.h"

#include <nlohmann/json.hpp>

namespace bodyspace::app {

std::vector<MeasuredFeature> measured_features(const body::FeatureMap& f) {
  std::vector<MeasuredFeature> out;
  for (std::size_t i = 0; i < f.names.size(); ++i) {
    // A person's height is their stature (ISO 7250-1, 4.1.2): a body asked for at 1.80 m is
    // made 1.80 m tall, not given the weights that people reported at 1.80 m have on average
    // (which left synthesized men of 1.80 m between 1.791 and 1.813, issue 35).
    if (f.names[i] == "height" || f.names[i] == "height_m") {
      out.push_back({i, "stature"});
      continue;
    }
    for (const auto& d : anthropometry::default_definitions())
      if (f.names[i] == d.name + "_m") out.push_back({i, d.name});
  }
  return out;
}

double Conformed::worst_miss() const {
  double worst = 0;
  for (double e : missed) worst = std::max(worst, std::isfinite(e) ? std::abs(e) : INFINITY);
  return worst;
}

Conformed conform_to_measurements(const body::ShapeModel& m, const body::FeatureMap& f, const anthropometry::Measurer& measurer,
                                  const std::vector<MeasuredFeature>& which, const Eigen::VectorXd& features, Eigen::VectorXd weights,
                                  int rounds, double tolerance_m) {
  std::vector<std::string> names;
  names.reserve(which.size());
  for (const auto& w : which) names.push_back(w.measurement);
  Conformed c;
  const Eigen::Index k = std::min<Eigen::Index>(weights.size(), f.map.rows());
  for (c.rounds = 0;; ++c.rounds) {
    c.measured = measurer.measure_some(m.body(weights), names);
    c.missed.assign(which.size(), 0);
    Eigen::VectorXd delta = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(f.names.size()));
    for (std::size_t i = 0; i < which.size(); ++i) {
      c.missed[i] = features(static_cast<Eigen::Index>(which[i].feature)) - c.measured[i];
      delta(static_cast<Eigen::Index>(which[i].feature)) = c.missed[i];
    }
    if (c.worst_miss() <= tolerance_m || c.rounds == rounds || !std::isfinite(c.worst_miss())) break;
    weights.head(k) += model::delta_weights(f, delta).head(k);
  }
  c.weights = std::move(weights);
  return c;
}

Conformed made_to_measure(const store::Connection& db, const store::StoredModel& m, const anthropometry::Measurer& measurer,
                          const std::vector<MeasuredFeature>& which, const Eigen::VectorXd& features, const std::string& who) {
  const body::FeatureMap& f = *m.features;
  Conformed c = conform_to_measurements(m.model, f, measurer, which, features, model::weights_for(f, features));
  // How far out along its components the made body lies.
  Eigen::Index worst_component = 0;
  double worst_sigma = 0;
  for (Eigen::Index i = 0; i < std::min(c.weights.size(), m.model.variances.size()); ++i)
    if (const double z = std::abs(c.weights(i)) / std::sqrt(m.model.variances(i)); z > worst_sigma) worst_sigma = z, worst_component = i;
  // The members' range of each measurement, from the stored columns (the program's names).
  const std::string ids = nlohmann::json(m.members).dump();
  std::string why;
  for (std::size_t i = 0; i < which.size(); ++i) {
    const std::string& column = f.names[which[i].feature];
    const std::string stored = which[i].measurement + "_m";  // the height's is the stature's
    store::Statement st = db.prepare("SELECT min(" + stored + "), max(" + stored + ") FROM fit_measurements WHERE fit_id IN (SELECT value FROM json_each(?))");
    st.bind(1, ids);
    const double asked = features(static_cast<Eigen::Index>(which[i].feature));
    std::string part;
    // The height was asked for past the members' range before it was made to measure (the
    // map's extrapolation): it still may be, within the reach and the components' sigma.
    const bool height = column == "height" || column == "height_m";
    if (!height && st.step() && !st.is_null(0)) {
      // A little beyond the members is still their population; far beyond, a linear model
      // would go on making bodies, but of no one it has seen.
      const double lo = st.real(0), hi = st.real(1), slack = kRangeSlack * (hi - lo);
      if (asked < lo - slack) part = fixed(asked, 3) + " is " + fixed(100 * (lo - asked), 1) + " cm below the members' least (" + fixed(lo, 3) + ")";
      if (asked > hi + slack) part = fixed(asked, 3) + " is " + fixed(100 * (asked - hi), 1) + " cm above the members' greatest (" + fixed(hi, 3) + ")";
    }
    if (part.empty() && !(std::abs(c.missed[i]) <= kMeasuredReachMetres))
      part = fixed(asked, 3) + ": the closest body has " + fixed(c.measured[i], 3);
    if (!part.empty()) why += (why.empty() ? "" : "; ") + column + " => " + part;
  }
  if (why.empty() && worst_sigma <= kMaxSigma) return c;
  if (worst_sigma > kMaxSigma)
    why += (why.empty() ? "" : "; ") + std::string("with the other features as given, its body would lie ") + fixed(worst_sigma, 1) +
           " standard deviations out along component " + std::to_string(worst_component + 1) + " (more than " + fixed(kMaxSigma, 0) + ")";
  throw_usage(who + ": outside what model '" + m.name + "' can reach: " + why);
}

}  // namespace bodyspace::app
