#include "transfer/makehuman_joints.h"

#include <algorithm>
#include <atomic>
#include <mutex>

#include "body/population.h"
#include "common/errors.h"
#include "common/parallel.h"

namespace bodyspace::transfer {

JointSet makehuman_joint_set(body::MakeHuman& model, int count, std::uint64_t seed) {
  body::PopulationOptions o;
  o.count = count;
  o.seed = seed;
  o.validate();
  JointSet set;
  set.bodies.resize(static_cast<std::size_t>(count));
  set.joints.resize(static_cast<std::size_t>(count));
  parallel_for(count, o.threads, [&](std::int64_t item, int) {
    const auto i = static_cast<int>(item);
    body::Person p = body::draw_person(o, i);
    body::ComposedBody rest;
    set.bodies[static_cast<std::size_t>(i)] = body::realise_person(model, p, &rest);
    set.joints[static_cast<std::size_t>(i)] = body::joint_positions(model.skeleton(), rest.full);
  });
  return set;
}

JointErrors joint_errors(const JointRegressor& r, const JointSet& set) {
  JointErrors e;
  std::vector<double> all;
  std::map<std::string, double> worst;
  for (std::size_t i = 0; i < set.bodies.size(); ++i) {
    const auto got = r.apply(set.bodies[i]);
    for (const auto& [name, at] : got) {
      const auto it = set.joints[i].find(name);
      if (it == set.joints[i].end()) continue;
      const double d = 1000 * (at - it->second).norm();
      all.push_back(d);
      worst[name] = std::max(worst[name], d);
    }
  }
  if (all.empty()) return e;
  std::sort(all.begin(), all.end());
  double sum = 0;
  for (double d : all) sum += d;
  e.mean_mm = sum / static_cast<double>(all.size());
  e.p95_mm = all[static_cast<std::size_t>(0.95 * static_cast<double>(all.size() - 1))];
  e.max_mm = all.back();
  for (const auto& [name, d] : worst)
    if (d == e.max_mm) e.worst_joint = name;
  e.joints = worst.size();
  e.bodies = set.bodies.size();
  return e;
}

}  // namespace bodyspace::transfer
