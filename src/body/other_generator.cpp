#include "body/other_generator.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "body/population.h"
#include "common/random.h"
#include "mesh/geometry.h"

namespace bodyspace::body {
namespace {

// Local modifiers the project's population leaves out (a hand's and the translations' too).
std::vector<const Modifier*> held_out_modifiers(const MakeHuman& model) {
  static const std::vector<std::string> groups = {"torso", "hip", "stomach", "buttocks", "armslegs", "neck", "pelvis"};
  const auto& own = population_modifiers();
  std::vector<const Modifier*> pool;
  for (const Modifier& m : model.modifiers())
    if (std::find(groups.begin(), groups.end(), m.group) != groups.end() && std::find(own.begin(), own.end(), m.name) == own.end() &&
        m.name.find("hand") == std::string::npos && m.name.find("trans") == std::string::npos)
      pool.push_back(&m);
  return pool;
}

constexpr int kBumps = 60;
constexpr double kBumpRadiusMinM = 0.03, kBumpRadiusMaxM = 0.08;

}  // namespace

mesh::Points skin_bumps(const mesh::Points& positions, const mesh::Triangles& triangles, double amplitude_m, std::uint64_t seed) {
  if (!(amplitude_m > 0)) return positions;
  Random rng(seed);
  const mesh::Points normals = mesh::vertex_normals(positions, triangles);
  Eigen::VectorXd field = Eigen::VectorXd::Zero(positions.rows());
  for (int b = 0; b < kBumps; ++b) {
    const auto centre = static_cast<Eigen::Index>(rng.uniform() * static_cast<double>(positions.rows()));
    const double radius = rng.uniform(kBumpRadiusMinM, kBumpRadiusMaxM), sign = rng.uniform() < 0.5 ? -1 : 1;
    const double height = sign * rng.uniform(0.5, 1.0);
    for (Eigen::Index v = 0; v < positions.rows(); ++v) {
      const double d2 = (positions.row(v) - positions.row(centre)).squaredNorm();
      if (d2 < 9 * radius * radius) field(v) += height * std::exp(-d2 / (2 * radius * radius));
    }
  }
  const double largest = field.cwiseAbs().maxCoeff();
  if (!(largest > 0)) return positions;
  mesh::Points out = positions;
  for (Eigen::Index v = 0; v < positions.rows(); ++v) out.row(v) += (amplitude_m / largest) * field(v) * normals.row(v);
  return out;
}

OtherPerson draw_other_person(MakeHuman& model, const OtherPersonOptions& o, int index) {
  PopulationOptions po;
  po.seed = o.seed;
  const Person person = draw_person(po, index);
  Random rng = Random::stream(o.seed * 7919 + 13, static_cast<std::uint64_t>(index));
  std::vector<const Modifier*> pool = held_out_modifiers(model);
  std::vector<LocalTarget> locals;
  const int count = 8 + static_cast<int>(rng.uniform() * 8);
  for (int k = 0; k < count && !pool.empty(); ++k) {
    const auto pick = static_cast<size_t>(rng.uniform() * static_cast<double>(pool.size()));
    const Modifier* m = pool[pick];
    pool.erase(pool.begin() + static_cast<std::ptrdiff_t>(pick));
    const double value = m->min_end.empty() ? rng.uniform(0, 0.6) : rng.uniform(-0.6, 0.6);
    for (const LocalTarget& t : m->targets_for(value)) locals.push_back(t);
  }
  const ComposedBody composed = model.compose(person.macro, locals);
  static const std::vector<std::string> posed = {"spine04", "spine02", "neck02", "head", "upperarm01.L", "upperarm01.R",
                                                 "lowerarm01.L", "lowerarm01.R", "upperleg01.L", "upperleg01.R", "lowerleg01.L",
                                                 "lowerleg01.R", "foot.L", "foot.R", "neck03", "shoulder01.L", "shoulder01.R"};
  const Skeleton& sk = model.skeleton();
  std::vector<Eigen::Matrix3d> rot(sk.bones.size(), Eigen::Matrix3d::Identity());
  OtherPerson out;
  for (const std::string& bone : posed) {
    const Eigen::Vector3d axis(rng.normal(), rng.normal(), rng.normal());
    const double deg = rng.uniform(o.pose_min_deg, o.pose_max_deg) * (rng.uniform() < 0.5 ? -1 : 1);
    out.pose_max_deg = std::max(out.pose_max_deg, std::abs(deg));
    rot[static_cast<size_t>(sk.bone_index(bone))] = Eigen::AngleAxisd(deg * M_PI / 180, axis.normalized()).toRotationMatrix();
  }
  mesh::Points body = model.body_positions(skin(sk, model.skin_weights(), composed.bones, rot, composed.full));
  out.rest = model.body_positions(composed.full);
  const mesh::Triangles& triangles = model.body_template().mesh.triangles;
  if (o.bump_max_mm > 0) {
    // Drawn from their own stream, so that the people with bumps are the people without.
    Random bump_rng = Random::stream(o.seed * 104729 + 7, static_cast<std::uint64_t>(index));
    out.bump_mm = bump_rng.uniform(o.bump_min_mm, o.bump_max_mm);
    const std::uint64_t field_seed = bump_rng.next();
    // The field is made on the rest body and carried to the posed one by its displacement
    // along the rest normals: the same skin moved, as a pose would move it.
    const mesh::Points bumped = skin_bumps(out.rest, triangles, out.bump_mm / 1000, field_seed);
    const mesh::Points bumped_posed = model.body_positions(skin(sk, model.skin_weights(), composed.bones, rot, [&] {
      mesh::Points full = composed.full;
      full.topRows(bumped.rows()) = bumped;
      return full;
    }()));
    out.rest = bumped;
    body = bumped_posed;
  }
  if (o.turn) {
    out.yaw_deg = rng.uniform(-180, 180);
    const Eigen::Matrix3d R = Eigen::AngleAxisd(out.yaw_deg * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
    const double shift_angle = rng.uniform(0, 2 * M_PI), shift = rng.uniform(0, 0.3);
    const Eigen::RowVector3d t(shift * std::cos(shift_angle), 0, shift * std::sin(shift_angle));
    out.truth = (body * R.transpose()).rowwise() + t;
  } else {
    out.truth = body;
  }
  out.sex = person.sex;
  return out;
}

}  // namespace bodyspace::body
