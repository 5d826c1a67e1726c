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

// A BVH file's words, read front to back: the hierarchy's joints and their channels, then
// one frame of the motion. Errors name the line of the word being read.
class BvhReader {
 public:
  BvhReader(std::string_view text, std::string_view source) : w_(words(text)), source_(source) {}

  // HIERARCHY: each ROOT/JOINT's name and channels, in file order (End Sites are skipped).
  std::vector<Joint> read_hierarchy() {
    std::vector<Joint> joints;
    expect("HIERARCHY");
    int depth = 0;
    do {
      if (i_ >= w_.size()) fail("the hierarchy ends early");
      const std::string& t = w_[i_].text;
      if (t == "ROOT" || t == "JOINT") {
        ++i_;
        joints.push_back(read_joint());
        ++depth;
      } else if (t == "End") {
        ++i_;
        skip_end_site();
      } else if (t == "}") {
        ++i_;
        --depth;
      } else {
        fail("unexpected '" + t + "' in the hierarchy");
      }
    } while (depth > 0);
    return joints;
  }

  // MOTION's header, then skips to the first value of `frame`.
  void seek_frame(int frame, const std::vector<Joint>& joints) {
    expect("MOTION");
    expect("Frames:");
    const double frames = number();
    expect("Frame");
    expect("Time:");
    number();
    if (frame < 0 || frame >= frames) fail("there is no frame " + std::to_string(frame) + " (the file has " + std::to_string(static_cast<int>(frames)) + ")");
    std::size_t per_frame = 0;
    for (const auto& j : joints) per_frame += j.channels.size();
    i_ += per_frame * static_cast<std::size_t>(frame);
    if (i_ > w_.size()) fail("the motion has fewer values than its frames need");
  }

  // The frame's rotations, joint by joint (positions are read and ignored: the body stays
  // where it stands).
  Pose read_frame(const std::vector<Joint>& joints) {
    // BVH (as MakeHuman writes it) is Z-up; bodyspace is Y-up: a rotation of -90 degrees
    // about X takes one to the other.
    const Eigen::Matrix3d to_y_up = Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
    Pose pose;
    for (const auto& j : joints) {
      Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
      for (const auto& c : j.channels) {
        if (i_ >= w_.size()) fail("the frame has too few values");
        const double v = number();
        if (c[1] != 'r') continue;
        const Eigen::Vector3d axis = c[0] == 'X' ? Eigen::Vector3d::UnitX() : c[0] == 'Y' ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitZ();
        r = r * Eigen::AngleAxisd(v * M_PI / 180, axis).toRotationMatrix();
      }
      pose.rotations[j.name] = to_y_up * r * to_y_up.transpose();
    }
    return pose;
  }

 private:
  // After ROOT or JOINT: the name, "{", the offset (ignored) and the channels.
  Joint read_joint() {
    if (i_ >= w_.size()) fail("a joint without a name");
    Joint joint{w_[i_++].text, {}};
    expect("{");
    expect("OFFSET");
    for (int k = 0; k < 3; ++k) number();
    expect("CHANNELS");
    const double n = number();
    if (n < 0 || n > 6 || n != std::floor(n)) fail("a joint has 0 to 6 channels");
    for (int k = 0; k < static_cast<int>(n); ++k) {
      if (i_ >= w_.size()) fail("the channels end early");
      const std::string& c = w_[i_].text;
      if (c != "Xposition" && c != "Yposition" && c != "Zposition" && c != "Xrotation" && c != "Yrotation" && c != "Zrotation")
        fail("unknown channel '" + c + "'");
      joint.channels.push_back(w_[i_++].text);
    }
    return joint;
  }

  // After End: "Site { OFFSET x y z }", which carries nothing a pose needs.
  void skip_end_site() {
    expect("Site");
    expect("{");
    expect("OFFSET");
    for (int k = 0; k < 3; ++k) number();
    expect("}");
  }

  [[noreturn]] void fail(const std::string& what) const {
    const int line = i_ < w_.size() ? w_[i_].line : (w_.empty() ? 1 : w_.back().line);
    throw_input(std::string(source_) + ":" + std::to_string(line) + ": " + what);
  }

  void expect(const char* word) {
    if (i_ >= w_.size() || w_[i_].text != word) fail(std::string("expected ") + word);
    ++i_;
  }

  double number() {
    if (i_ >= w_.size()) fail("expected a number");
    try {
      std::size_t used = 0;
      const double v = std::stod(w_[i_].text, &used);
      if (used != w_[i_].text.size()) throw std::invalid_argument("");
      ++i_;
      return v;
    } catch (const std::exception&) {
      fail("'" + w_[i_].text + "' is not a number");
    }
  }

  const std::vector<Word> w_;
  const std::string_view source_;
  std::size_t i_ = 0;
};

}  // namespace

Pose parse_bvh(std::string_view text, std::string_view source, int frame) {
  BvhReader reader(text, source);
  const std::vector<Joint> joints = reader.read_hierarchy();
  reader.seek_frame(frame, joints);
  return reader.read_frame(joints);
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
