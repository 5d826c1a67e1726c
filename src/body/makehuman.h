// The MakeHuman body model: the base mesh with its helpers, the template (its `body`
// group), morph targets (macro-weighted and local), skeleton and skin weights.
#pragma once
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "body/data_dir.h"
#include "body/landmarks.h"
#include "body/macro.h"
#include "body/skeleton.h"
#include "body/target.h"
#include "mesh/mesh.h"

namespace bodyspace::body {

/// The template every fitted body shares: connectivity, UVs, landmarks, rig.
struct Template {
  mesh::Mesh mesh;                 ///< the neutral body: 13380 vertices, 26756 triangles, metres, per-vertex UVs
  mesh::Uvs texcoords;             ///< base.obj's UV table, for seam-exact texturing
  mesh::Triangles corner_texcoords;  ///< per triangle corner: index into texcoords
  std::vector<int> seam_vertices;  ///< vertices with more than one UV (mesh.uvs holds the first)
  std::vector<Landmark> landmarks;
  std::map<std::string, Eigen::Vector3d> rest_bone_heads;  ///< joints of the neutral body
  std::map<std::string, Eigen::Vector3d> rest_bone_tails;

  int vertex_count() const { return mesh.vertex_count(); }
  /// Index of a landmark by name, or -1.
  int landmark_index(const std::string& name) const;
};

/// A local (non-macro) target by name and weight. `name` is the file's path under
/// targets/ without ".target" ("measure/measure-waist-circ-incr") or just its stem
/// ("measure-waist-circ-incr").
struct LocalTarget {
  std::string name;
  double weight = 0;
};

/// A modifier as MakeHuman's sliders see it: one value in [-1,1] choosing between two
/// opposite targets ("measure-waist-circ": -1 = decr, +1 = incr), or in [0,1] for a
/// one-sided target.
struct Modifier {
  std::string group;   ///< modifiers/*.json group (targets sub-folder)
  std::string name;    ///< e.g. "measure-waist-circ"
  std::string min_end, max_end;  ///< e.g. "decr", "incr"; empty for one-sided modifiers

  /// The local targets a value of this modifier means.
  std::vector<LocalTarget> targets_for(double value) const;
  std::string id() const { return min_end.empty() ? name : name + "-" + min_end + "|" + max_end; }
};

/// A body composed from the model: all base-mesh vertices (helpers too) and its joints.
struct ComposedBody {
  mesh::Points full;       ///< all base.obj vertices, metres, targets applied
  BonePositions bones;     ///< joint positions computed on `full`
};

class MakeHuman {
 public:
  /// Loads base.obj, the skeleton and skin weights, and indexes the targets.
  /// \throw Error(data/input) naming the file at fault.
  explicit MakeHuman(const DataLocation& location);

  const DataLocation& location() const { return location_; }
  const Template& body_template() const { return template_; }
  const mesh::Points& base_positions() const { return base_; }   ///< all base.obj vertices, metres
  int base_vertex_count() const { return static_cast<int>(base_.rows()); }
  const Skeleton& skeleton() const { return skeleton_; }
  const SkinWeights& skin_weights() const { return weights_; }
  const std::vector<Modifier>& modifiers() const { return modifiers_; }
  const Modifier* find_modifier(const std::string& id_or_name) const;

  /// A parsed target, by path under targets/ (with or without ".target") or by stem.
  /// Parsed once and cached; safe to call from several threads.
  /// \throw Error(data) when no such target exists; Error(input) when it is malformed.
  std::shared_ptr<const Target> target(const std::string& name);

  /// base + macro targets weighted for `macro` + local targets; joints computed on it.
  ComposedBody compose(const MacroParameters& macro, const std::vector<LocalTarget>& locals = {});

  /// The template-topology part of a composed body (its first vertex_count rows).
  mesh::Points body_positions(const mesh::Points& full) const {
    return full.topRows(template_.vertex_count());
  }

 private:
  DataLocation location_;
  mesh::Points base_;
  Template template_;
  Skeleton skeleton_;
  SkinWeights weights_;
  std::vector<Modifier> modifiers_;
  std::vector<std::string> macro_files_;  // macrodetails targets, relative to targets/
  std::map<std::string, std::string> target_paths_;  // stem and relative path -> relative path
  std::map<std::string, std::shared_ptr<const Target>> cache_;
  std::mutex cache_mutex_;
};

}  // namespace bodyspace::body
