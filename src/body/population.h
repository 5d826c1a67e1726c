// A seeded population of MakeHuman adults: demographics drawn from plausible
// distributions, local targets for individual detail, optional small pose changes.
// The project's source of realistic test bodies; the same seed gives the same bytes.
#pragma once
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "body/macro.h"
#include "body/makehuman.h"
#include "body/measurements.h"

namespace bodyspace::body {

enum class SexChoice { female, male, mixed };

struct PopulationOptions {
  int count = 20;               ///< bodies to make (1..100000)
  std::uint64_t seed = 1;       ///< same seed, same people, same bytes
  SexChoice sex = SexChoice::mixed;  ///< mixed: each body female or male with p = 1/2
  double age_min = 18;          ///< years, adults only: 18 <= min <= max <= 90
  double age_max = 80;
  double pose_deg = 0;          ///< max rotation of each posed joint, degrees (0..30); 0 = rest pose
  int threads = 0;              ///< 0: one per core

  /// \throw Error(usage) naming the bad field.
  void validate() const;
};

/// The local modifiers every generated body sets (one column each in demographics.csv).
const std::vector<std::string>& population_modifiers();

/// One generated person: what was drawn, and what the body measures.
struct Person {
  std::string id;
  char sex = 'F';
  double age_years = 0;
  double target_stature_m = 0;  ///< drawn; realise_person solves macro.height to meet it
  double target_bmi = 0;        ///< drawn; realise_person solves macro.weight to meet it
  MacroParameters macro;        ///< height and weight are final only after realise_person
  std::vector<double> modifier_values;  ///< parallel to population_modifiers(), in [-1,1]
  struct PoseChange {
    std::string bone;
    Eigen::Vector3d axis;  ///< unit, world axes of the rest pose
    double degrees = 0;
  };
  std::vector<PoseChange> pose;  ///< empty: rest pose
  Measurements measured;
};

/// Draws the parameters of person `index` (no geometry): deterministic in (seed, index).
Person draw_person(const PopulationOptions& options, int index);

/// Makes the body of a drawn person in template topology (posed when person.pose is set):
/// solves macro.height and macro.weight so that the rest-pose body meets the drawn stature
/// and BMI (MakeHuman's targets are piecewise linear in each parameter, so a secant step
/// per side of 0.5 lands within millimetres), and fills person.measured from the rest pose.
/// `rest` (optional) receives the composed body in rest pose: all base-mesh vertices and
/// its bones, for the joints of the person.
mesh::Points realise_person(MakeHuman& model, Person& person, ComposedBody* rest = nullptr);

/// Generates the population into `out_dir`: bodies/<id>.ply (binary PLY, template
/// topology), demographics.csv, manifest.csv (the same, ready for `bodyspace import`) and
/// population.json (the options). Files are written
/// atomically; demographics.csv last. `on_body` is called once per finished body.
std::vector<Person> generate_population(MakeHuman& model, const PopulationOptions& options,
                                        const std::filesystem::path& out_dir,
                                        const std::function<void()>& on_body = {});

/// MakeHuman's own shape directions in template topology (3n x b, one column a change of the
/// rest body): each macro parameter (gender, weight, muscle, height, proportions, age) to
/// either end from the neutral body, per sex, and one end of each of population_modifiers()
/// (without them a rest body's upper arms were estimated 17 degrees off, measured). What pose
/// estimation lets a reference body's shape follow (body::set_shape_basis).
Eigen::MatrixXd shape_directions(MakeHuman& model);

/// Min, median and max of measured stature and weight, per sex.
struct SexSummary {
  char sex = 'F';
  int count = 0;
  double stature_min = 0, stature_median = 0, stature_max = 0;
  double weight_min = 0, weight_median = 0, weight_max = 0;
};
std::vector<SexSummary> summarise(const std::vector<Person>& people);

/// The demographics table as CSV (header + one row per person).
std::string demographics_csv(const std::vector<Person>& people);

/// The import manifest: subject, ethnicity (the largest share), fitted (bodies/<id>.ply),
/// then demographics_csv's columns (the rest become free attributes on import).
std::string manifest_csv(const std::vector<Person>& people);

}  // namespace bodyspace::body
