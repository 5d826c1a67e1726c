#include "transfer/pose.h"

#include <cctype>
#include <cmath>
#include <vector>

#include <Eigen/Geometry>

#include "common/errors.h"
#include "common/file_util.h"

namespace bodyspace::transfer {
namespace {

struct Word {
  std::string text;
  int line;
};

std::vector<Word> words(std::string_view text) {
  std::vector<Word> out;
  int line = 1;
  std::size_t i = 0;
  while (i < text.size()) {
    if (text[i] == '\n') ++line;
    if (std::isspace(static_cast<unsigned char>(text[i]))) {
      ++i;
      continue;
    }
    const std::size_t b = i;
    while (i < text.size() && !std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    out.push_back({std::string(text.substr(b, i - b)), line});
  }
  return out;
}

struct Joint {
  std::string name;
  std::vector<std::string> channels;
};

}  // namespace

Pose parse_bvh(std::string_view text, std::string_view source, int frame) {
  const auto w = words(text);
  std::size_t i = 0;
  auto fail = [&](const std::string& what) -> void {
    const int line = i < w.size() ? w[i].line : (w.empty() ? 1 : w.back().line);
    throw_input(std::string(source) + ":" + std::to_string(line) + ": " + what);
  };
  auto expect = [&](const char* word) {
    if (i >= w.size() || w[i].text != word) fail(std::string("expected ") + word);
    ++i;
  };
  auto number = [&]() {
    if (i >= w.size()) fail("expected a number");
    try {
      std::size_t used = 0;
      const double v = std::stod(w[i].text, &used);
      if (used != w[i].text.size()) throw std::invalid_argument("");
      ++i;
      return v;
    } catch (const std::exception&) {
      fail("'" + w[i].text + "' is not a number");
    }
    return 0.0;
  };
  std::vector<Joint> joints;
  expect("HIERARCHY");
  int depth = 0;
  do {
    if (i >= w.size()) fail("the hierarchy ends early");
    const std::string& t = w[i].text;
    if (t == "ROOT" || t == "JOINT") {
      ++i;
      if (i >= w.size()) fail("a joint without a name");
      joints.push_back({w[i++].text, {}});
      expect("{");
      ++depth;
      expect("OFFSET");
      for (int k = 0; k < 3; ++k) number();
      expect("CHANNELS");
      const double n = number();
      if (n < 0 || n > 6 || n != std::floor(n)) fail("a joint has 0 to 6 channels");
      for (int k = 0; k < static_cast<int>(n); ++k) {
        if (i >= w.size()) fail("the channels end early");
        const std::string& c = w[i].text;
        if (c != "Xposition" && c != "Yposition" && c != "Zposition" && c != "Xrotation" && c != "Yrotation" && c != "Zrotation")
          fail("unknown channel '" + c + "'");
        joints.back().channels.push_back(w[i++].text);
      }
    } else if (t == "End") {
      ++i;
      expect("Site");
      expect("{");
      expect("OFFSET");
      for (int k = 0; k < 3; ++k) number();
      expect("}");
    } else if (t == "}") {
      ++i;
      --depth;
    } else {
      fail("unexpected '" + t + "' in the hierarchy");
    }
  } while (depth > 0);
  expect("MOTION");
  expect("Frames:");
  const double frames = number();
  expect("Frame");
  expect("Time:");
  number();
  if (frame < 0 || frame >= frames) fail("there is no frame " + std::to_string(frame) + " (the file has " + std::to_string(static_cast<int>(frames)) + ")");
  std::size_t per_frame = 0;
  for (const auto& j : joints) per_frame += j.channels.size();
  i += per_frame * static_cast<std::size_t>(frame);
  if (i > w.size()) fail("the motion has fewer values than its frames need");
  // BVH (as MakeHuman writes it) is Z-up; bodyspace is Y-up: a rotation of -90 degrees
  // about X takes one to the other.
  const Eigen::Matrix3d to_y_up = Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  Pose pose;
  for (const auto& j : joints) {
    Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
    for (const auto& c : j.channels) {
      if (i >= w.size()) fail("the frame has too few values");
      const double v = number();
      if (c[1] != 'r') continue;  // positions: the body stays where it stands
      const Eigen::Vector3d axis = c[0] == 'X' ? Eigen::Vector3d::UnitX() : c[0] == 'Y' ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
      r = r * Eigen::AngleAxisd(v * M_PI / 180, axis).toRotationMatrix();
    }
    pose.rotations[j.name] = to_y_up * r * to_y_up.transpose();
  }
  return pose;
}

Pose read_bvh(const std::filesystem::path& path, int frame) { return parse_bvh(read_file(path), path.string(), frame); }

std::vector<Eigen::Matrix3d> pose_rotations(const Pose& pose, const body::Skeleton& skeleton, const std::string& source) {
  std::vector<Eigen::Matrix3d> out(skeleton.bones.size(), Eigen::Matrix3d::Identity());
  std::string unknown;
  int count = 0;
  for (const auto& [bone, r] : pose.rotations) {
    const int b = skeleton.bone_index(bone);
    if (b < 0) {
      // MakeHuman's own poses name bones of richer rigs (metatarsals) and leave them at
      // rest; those are harmless. A pose that turns a bone the skeleton lacks is an error.
      const double degrees = Eigen::AngleAxisd(r).angle() * 180 / M_PI;
      if (degrees > 0.01 && count++ < 10) unknown += (unknown.empty() ? "" : ", ") + bone + " (" + std::to_string(degrees).substr(0, 5) + " deg)";
      continue;
    }
    out[static_cast<std::size_t>(b)] = r;
  }
  if (count)
    throw_input(source + ": the pose turns " + std::to_string(count) + " bone(s) the skeleton does not have: " + unknown + (count > 10 ? ", ..." : ""));
  return out;
}

}  // namespace bodyspace::transfer
