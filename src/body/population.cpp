#include "body/population.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <exception>
#include <nlohmann/json.hpp>

#include "common/errors.h"
#include "common/file_util.h"
#include "common/parallel.h"
#include "common/random.h"
#include "common/table.h"
#include "common/text.h"
#include "mesh/ply_io.h"

namespace bodyspace::body {
namespace {

double clamp(double v, double lo, double hi) { return std::min(hi, std::max(lo, v)); }

// Joints that a small pose change moves (both sides where paired).
const std::vector<std::string>& posed_bones() {
  static const std::vector<std::string> bones = {"spine03",      "neck01",       "upperarm01.L", "upperarm01.R",
                                                 "lowerarm01.L", "lowerarm01.R", "upperleg01.L", "upperleg01.R",
                                                 "lowerleg01.L", "lowerleg01.R", "foot.L",       "foot.R"};
  return bones;
}

}  // namespace

void PopulationOptions::validate() const {
  if (count < 1 || count > 100000) throw_usage("--count must be between 1 and 100000, got " + std::to_string(count));
  if (!(age_min >= 18 && age_max <= 90 && age_min <= age_max))
    throw_usage("--age must be MIN,MAX with 18 <= MIN <= MAX <= 90, got " + fixed(age_min, 1) + "," +
                fixed(age_max, 1));
  if (!(pose_deg >= 0 && pose_deg <= 30)) throw_usage("--pose-deg must lie in [0, 30], got " + fixed(pose_deg, 2));
  if (threads < 0) throw_usage("threads must be >= 0");
}

const std::vector<std::string>& population_modifiers() {
  // Measures a tailor or an anthropometrist varies between people of the same macro
  // shape, each a MakeHuman decr/incr modifier.
  static const std::vector<std::string> mods = {
      "measure-neck-circ",       "measure-upperarm-circ",   "measure-bust-circ", "measure-waist-circ",
      "measure-hips-circ",       "measure-thigh-circ",      "measure-calf-circ", "measure-shoulder-dist",
      "measure-upperleg-height", "measure-lowerleg-height", "stomach-pregnant",  "buttocks-volume",
      "torso-scale-depth",       "hip-scale-horiz"};
  return mods;
}

Person draw_person(const PopulationOptions& options, int index) {
  Random rng = Random::stream(options.seed, static_cast<std::uint64_t>(index));
  Person p;
  char id[64];
  std::snprintf(id, sizeof(id), "mh%llu_%04d", static_cast<unsigned long long>(options.seed), index + 1);
  p.id = id;
  const bool female = options.sex == SexChoice::female || (options.sex == SexChoice::mixed && rng.uniform() < 0.5);
  p.sex = female ? 'F' : 'M';
  // MakeHuman's gender is a blend; real people sit near the ends with some spread.
  const double g = clamp(std::abs(rng.normal(0.0, 0.06)), 0.0, 0.25);
  p.macro.gender = female ? g : 1.0 - g;
  p.age_years = rng.uniform(options.age_min, options.age_max);
  p.macro.age = age_parameter_from_years(p.age_years);
  p.macro.muscle = clamp(rng.normal(0.5, 0.13), 0.1, 0.9);
  p.macro.proportions = clamp(rng.normal(0.6, 0.15), 0.1, 1.0);
  // Ethnic shares: a softmax of normal draws, so most people have one dominant share.
  double e[3];
  double sum = 0;
  for (double& v : e) sum += (v = std::exp(1.5 * rng.normal()));
  p.macro.african = e[0] / sum;
  p.macro.asian = e[1] / sum;
  p.macro.caucasian = 1.0 - p.macro.african - p.macro.asian;
  p.macro.caucasian = std::max(0.0, p.macro.caucasian);
  // Stature and BMI as adult surveys report them (CAESAR, NHANES-like figures): women
  // 1.63 +- 0.07 m, men 1.77 +- 0.075 m, a few cm less for a larger Asian share, and a
  // slow loss of stature after 50; BMI rises through middle age.
  const double mean_stature = (female ? 1.63 : 1.77) - 0.05 * p.macro.asian + 0.01 * p.macro.african -
                              0.0005 * std::max(0.0, p.age_years - 50.0);
  p.target_stature_m = clamp(rng.normal(mean_stature, female ? 0.07 : 0.075), mean_stature - 0.25, mean_stature + 0.25);
  const double mean_bmi = 23.0 + 4.0 * std::min(1.0, (p.age_years - 18.0) / 40.0);
  p.target_bmi = clamp(mean_bmi * std::exp(rng.normal(0.0, 0.15)), 17.0, 42.0);
  p.macro.height = 0.5;
  p.macro.weight = 0.5;
  for (size_t k = 0; k < population_modifiers().size(); ++k)
    p.modifier_values.push_back(clamp(rng.normal(0.0, 0.22), -0.6, 0.6));
  if (options.pose_deg > 0)
    for (const std::string& bone : posed_bones()) {
      Eigen::Vector3d axis(rng.normal(), rng.normal(), rng.normal());
      if (axis.norm() < 1e-9) axis = Eigen::Vector3d::UnitX();
      p.pose.push_back({bone, axis.normalized(), rng.uniform(-options.pose_deg, options.pose_deg)});
    }
  return p;
}

mesh::Points realise_person(MakeHuman& model, Person& person, ComposedBody* rest) {
  std::vector<LocalTarget> locals;
  const auto& mods = population_modifiers();
  for (size_t k = 0; k < mods.size(); ++k) {
    const Modifier* m = model.find_modifier(mods[k]);
    if (!m) throw_data("the MakeHuman data has no modifier '" + mods[k] + "'");
    for (const LocalTarget& t : m->targets_for(person.modifier_values[k])) locals.push_back(t);
  }
  const mesh::Triangles& triangles = model.body_template().mesh.triangles;
  // One parameter at a time: measure at 0.5 and at the end towards the target, then
  // interpolate linearly in the measure (sqrt of weight, which grows like surface area).
  auto solve = [&](double MacroParameters::*param, double target, auto&& measure_fn) {
    person.macro.*param = 0.5;
    const double mid = measure_fn(model.compose(person.macro, locals));
    const double end_value = target >= mid ? 1.0 : 0.0;
    person.macro.*param = end_value;
    const double end = measure_fn(model.compose(person.macro, locals));
    const double t = std::abs(end - mid) > 1e-12 ? (target - mid) / (end - mid) : 0.0;
    person.macro.*param = clamp(0.5 + (end_value - 0.5) * t, 0.0, 1.0);
  };
  auto stature = [&](const ComposedBody& b) { return measure(model.body_positions(b.full), triangles).stature_m; };
  solve(&MacroParameters::height, person.target_stature_m, stature);
  // Weight moves stature a little; the stature target is met again after it.
  const double target_weight = person.target_bmi * person.target_stature_m * person.target_stature_m;
  auto root_weight = [&](const ComposedBody& b) {
    return std::sqrt(measure(model.body_positions(b.full), triangles).mosteller_weight_kg);
  };
  solve(&MacroParameters::weight, std::sqrt(target_weight), root_weight);
  solve(&MacroParameters::height, person.target_stature_m, stature);
  ComposedBody body = model.compose(person.macro, locals);
  person.measured = measure(model.body_positions(body.full), triangles);
  if (rest) *rest = body;
  mesh::Points positions;
  if (!person.pose.empty()) {
    const Skeleton& sk = model.skeleton();
    std::vector<Eigen::Matrix3d> rot(sk.bones.size(), Eigen::Matrix3d::Identity());
    for (const Person::PoseChange& change : person.pose) {
      const int b = sk.bone_index(change.bone);
      if (b < 0) throw_data("the skeleton has no bone '" + change.bone + "'");
      rot[static_cast<size_t>(b)] = Eigen::AngleAxisd(change.degrees * M_PI / 180.0, change.axis).toRotationMatrix();
    }
    positions = model.body_positions(skin(sk, model.skin_weights(), body.bones, rot, body.full));
  } else {
    positions = model.body_positions(body.full);
  }
  return positions;
}

Eigen::MatrixXd shape_directions(MakeHuman& model) {
  const int n = model.body_template().vertex_count();
  std::vector<Eigen::VectorXd> cols;
  auto body = [&](const MacroParameters& m, const std::vector<LocalTarget>& locals) {
    const mesh::Points p = model.body_positions(model.compose(m, locals).full);
    Eigen::VectorXd v(3 * static_cast<Eigen::Index>(n));
    for (int i = 0; i < n; ++i) v.segment<3>(3 * i) = p.row(i).transpose();
    return v;
  };
  for (double gender : {0.0, 1.0}) {
    MacroParameters base;
    base.gender = gender;
    const Eigen::VectorXd at = body(base, {});
    if (gender == 1.0) {
      MacroParameters f = base;
      f.gender = 0;
      cols.push_back(at - body(f, {}));
    }
    for (double MacroParameters::*p : {&MacroParameters::weight, &MacroParameters::muscle, &MacroParameters::height,
                                       &MacroParameters::proportions, &MacroParameters::age})
      for (double end : {0.0, 1.0}) {
        MacroParameters m = base;
        m.*p = end;
        cols.push_back(body(m, {}) - at);
      }
    // One end of each measure modifier: the other is nearly its opposite, the same direction.
    for (const std::string& name : population_modifiers()) {
      const Modifier* mod = model.find_modifier(name);
      if (!mod) throw_data("the MakeHuman data has no modifier '" + name + "'");
      cols.push_back(body(base, mod->targets_for(1.0)) - at);
    }
  }
  Eigen::MatrixXd out(3 * static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(cols.size()));
  for (size_t c = 0; c < cols.size(); ++c) out.col(static_cast<Eigen::Index>(c)) = cols[c];
  return out;
}

std::vector<SexSummary> summarise(const std::vector<Person>& people) {
  std::vector<SexSummary> out;
  for (char sex : {'F', 'M'}) {
    std::vector<double> stature, weight;
    for (const Person& p : people)
      if (p.sex == sex) {
        stature.push_back(p.measured.stature_m);
        weight.push_back(p.measured.mosteller_weight_kg);
      }
    if (stature.empty()) continue;
    auto median = [](std::vector<double> v) {
      std::sort(v.begin(), v.end());
      const size_t n = v.size();
      return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
    };
    SexSummary s;
    s.sex = sex;
    s.count = static_cast<int>(stature.size());
    s.stature_min = *std::min_element(stature.begin(), stature.end());
    s.stature_max = *std::max_element(stature.begin(), stature.end());
    s.stature_median = median(stature);
    s.weight_min = *std::min_element(weight.begin(), weight.end());
    s.weight_max = *std::max_element(weight.begin(), weight.end());
    s.weight_median = median(weight);
    out.push_back(s);
  }
  return out;
}

std::string demographics_csv(const std::vector<Person>& people) {
  std::string out =
      "id,sex,age_years,height_m,weight_kg,african,asian,caucasian,gender,age,muscle,weight,height,proportions";
  for (const std::string& m : population_modifiers()) out += "," + m;
  out += ",pose_deg,surface_area_m2,volume_m3\n";
  for (const Person& p : people) {
    double pose_max = 0;
    for (const Person::PoseChange& change : p.pose) pose_max = std::max(pose_max, std::abs(change.degrees));
    out += p.id + "," + p.sex + "," + fixed(p.age_years, 2) + "," + fixed(p.measured.stature_m, 4) + "," +
           fixed(p.measured.mosteller_weight_kg, 2);
    for (double v : {p.macro.african, p.macro.asian, p.macro.caucasian, p.macro.gender, p.macro.age, p.macro.muscle,
                     p.macro.weight, p.macro.height, p.macro.proportions})
      out += "," + fixed(v, 6);
    for (double v : p.modifier_values) out += "," + fixed(v, 6);
    out += "," + fixed(pose_max, 3) + "," + fixed(p.measured.surface_area_m2, 4) + "," +
           fixed(p.measured.volume_m3, 5) + "\n";
  }
  return out;
}

std::string manifest_csv(const std::vector<Person>& people) {
  // The demographics with the import manifest's column names: each line's first field (id)
  // becomes subject, ethnicity and fitted; the body files are beside it.
  std::string out;
  for_each_line(demographics_csv(people), [&](std::string_view line, int line_no) {
    const std::string_view rest = line.substr(line.find(','));
    if (line_no == 1) {
      out += "subject,ethnicity,fitted" + std::string(rest) + "\n";
      return;
    }
    const Person& p = people[static_cast<size_t>(line_no - 2)];
    const MacroParameters& m = p.macro;
    const char* ethnicity = m.african >= m.asian && m.african >= m.caucasian ? "african"
                            : m.asian >= m.caucasian                         ? "asian"
                                                                             : "caucasian";
    out += p.id + "," + ethnicity + ",bodies/" + p.id + ".ply" + std::string(rest) + "\n";
  });
  return out;
}

std::vector<Person> generate_population(MakeHuman& model, const PopulationOptions& options,
                                        const std::filesystem::path& out_dir, const std::function<void()>& on_body) {
  options.validate();
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(out_dir, ec) && !fs::is_directory(out_dir, ec))
    throw_usage(out_dir.string() + ": exists and is not a directory");
  fs::create_directories(out_dir / "bodies", ec);
  if (ec) throw_input(out_dir.string() + ": cannot create: " + ec.message());

  std::vector<Person> people(static_cast<size_t>(options.count));
  for (int i = 0; i < options.count; ++i) people[static_cast<size_t>(i)] = draw_person(options, i);

  mesh::Mesh body;
  body.triangles = model.body_template().mesh.triangles;
  parallel_for(options.count, options.threads, [&](std::int64_t i, int) {
    mesh::Mesh m;
    m.triangles = body.triangles;
    Person& p = people[static_cast<size_t>(i)];
    m.positions = realise_person(model, p);
    mesh::write_ply(m, out_dir / "bodies" / (p.id + ".ply"),
                    {mesh::PlyFormat::binary_little_endian, false, "bodyspace makehuman " + p.id});
    if (on_body) on_body();
  });

  nlohmann::ordered_json meta;
  meta["generator"] = "bodyspace makehuman";
  meta["count"] = options.count;
  meta["seed"] = options.seed;
  meta["sex"] = options.sex == SexChoice::female ? "F" : options.sex == SexChoice::male ? "M" : "mixed";
  meta["age_min"] = options.age_min;
  meta["age_max"] = options.age_max;
  meta["pose_deg"] = options.pose_deg;
  meta["template_vertices"] = model.body_template().vertex_count();
  meta["modifiers"] = population_modifiers();
  write_file_atomic(out_dir / "population.json", meta.dump(2) + "\n");
  write_file_atomic(out_dir / "manifest.csv", manifest_csv(people));
  write_file_atomic(out_dir / "demographics.csv", demographics_csv(people));
  return people;
}

}  // namespace bodyspace::body
