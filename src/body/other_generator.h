// People from "another generator": test bodies that no model, basis or tuning of the project
// was made from. The project's population (body/population.h) draws MakeHuman's macros and
// its own set of measure modifiers, and what is made of it (the rig's shape directions that
// pose estimation uses, a PCA of that population as bench_bias's MakeHuman space) holds
// nothing else. An other person carries
// 8-15 random local modifiers outside that set (torso, hips, stomach, buttocks, arms and
// legs, neck, pelvis), is posed on 17 bones of the full skeleton (among them neck02, neck03
// and both shoulder01, which the rig's 21 major joints lack), and may carry smooth bumps of
// the skin that no MakeHuman target makes: the fair test of a prior made of those targets.
#pragma once
#include <cstdint>

#include "body/makehuman.h"
#include "mesh/mesh.h"

namespace bodyspace::body {

struct OtherPersonOptions {
  std::uint64_t seed = 4242;
  double pose_min_deg = 0, pose_max_deg = 5;  ///< each posed bone turned by this much, either way
  /// The skin's bumps: 0 none; otherwise a smooth random field along the normals whose largest
  /// displacement is drawn in [bump_min_mm, bump_max_mm].
  double bump_min_mm = 0, bump_max_mm = 0;
  bool turn = true;  ///< turned by a yaw in +-180 degrees and shifted up to 0.3 m
};

struct OtherPerson {
  char sex = 'F';
  mesh::Points rest;   ///< the body in MakeHuman's rest pose, with its bumps, not placed
  mesh::Points truth;  ///< posed, bumped, turned and shifted: what is scanned
  double yaw_deg = 0, pose_max_deg = 0;
  double bump_mm = 0;  ///< the largest displacement of the bumps
};

/// Person `index` of the other generator: deterministic in (options, index).
OtherPerson draw_other_person(MakeHuman& model, const OtherPersonOptions& options, int index);

/// A smooth random displacement of `positions` along their normals, largest |displacement|
/// `amplitude_m`: a sum of Gaussian bumps (radius 3-8 cm, either sign) about random vertices.
mesh::Points skin_bumps(const mesh::Points& positions, const mesh::Triangles& triangles, double amplitude_m, std::uint64_t seed);

}  // namespace bodyspace::body
