// Bodies made to measure: a model whose features are measurements of the set (CREATE MODEL
// ... features = (stature_m, waist_girth_m, ...), the stored columns) predicts the PCA
// weights of a person with given measurements, but a linear prediction is off by a
// centimetre or two, and the people of those features that synthesis draws around it more.
// So the body is measured again and its weights moved, through the same feature map, by what
// it misses, until each measurement lies within a millimetre of the request.
#pragma once
#include <string>
#include <vector>

#include <Eigen/Core>

#include "anthropometry/measurer.h"
#include "model/features.h"
#include "model/shape_model.h"
#include "store/models.h"
#include "store/sqlite.h"

namespace bodyspace::app {

/// A feature of a model's map that is a measurement of the set: its index among the
/// features, and the measurement's name.
/// How far from a requested measurement a made body may stay before the request counts as
/// outside what the model can reach.
constexpr double kMeasuredReachMetres = 0.005;

struct MeasuredFeature {
  std::size_t feature = 0;
  std::string measurement;
};
/// The features whose name is a stored measurement column (`waist_girth_m`: the measurement
/// `waist_girth`), and the height (`height` or `height_m`: the stature); the others (age,
/// weight) are predicted and left as they come.
std::vector<MeasuredFeature> measured_features(const body::FeatureMap& f);

struct Conformed {
  Eigen::VectorXd weights;
  std::vector<double> measured;  ///< per measured feature, metres, after the last round
  std::vector<double> missed;    ///< requested minus measured
  int rounds = 0;
  double worst_miss() const;
};

/// Moves `weights` (of model `m`, a body whose features were requested as `features`, in
/// the map's order) until its measured features lie within `tolerance_m` of the request, or
/// `rounds` rounds have passed: each round measures the body and adds the map's change in
/// weights for the features it misses (delta w = M delta f, Allen et al. 2003, 4.2).
Conformed conform_to_measurements(const body::ShapeModel& m, const body::FeatureMap& f, const anthropometry::Measurer& measurer,
                                  const std::vector<MeasuredFeature>& which, const Eigen::VectorXd& features, Eigen::VectorXd weights,
                                  int rounds = 8, double tolerance_m = 0.001);

/// Bodies further out than this along any component (in standard deviations) are not of the
/// population the model knows: a linear model reaches any measurement by going there.
constexpr double kMaxSigma = 4.0;
/// And requests further outside the members' range of a measurement than this share of it.
constexpr double kRangeSlack = 0.1;

/// The average person with these features (in the map's order), made to measure.
/// \throw Error(usage), starting with `who` ("synthesize()", "model 'm'"), for a request
/// outside what the model can reach: each measurement the made body misses by more than
/// kMeasuredReachMetres, or that lies beyond the members' range by more than kRangeSlack of it,
/// named with the range and how far outside it is; and the component it would take more
/// than kMaxSigma along.
Conformed made_to_measure(const store::Connection& db, const store::StoredModel& m, const anthropometry::Measurer& measurer,
                          const std::vector<MeasuredFeature>& which, const Eigen::VectorXd& features, const std::string& who);

}  // namespace bodyspace::app
