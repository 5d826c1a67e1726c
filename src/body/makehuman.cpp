#include "body/makehuman.h"

#include <algorithm>
#include <set>

#include <nlohmann/json.hpp>

#include "common/errors.h"
#include "common/file_util.h"
#include "mesh/obj_io.h"

namespace bodyspace::body {
namespace {

// The body surface is base.obj's first 13380 vertices (its `body` group, in file order).
constexpr const char* kBodyGroup = "body";

Template build_template(const mesh::ObjFile& obj, const std::string& src) {
  std::vector<int> used;
  Template t;
  t.mesh = mesh::select_group(obj, kBodyGroup, &used);
  for (size_t i = 0; i < used.size(); ++i)
    if (used[i] != static_cast<int>(i))
      throw_data(src + ": group 'body' does not use vertices 1.." + std::to_string(used.size()) +
                 " in file order (vertex " + std::to_string(used[i] + 1) + " at position " + std::to_string(i + 1) + ")");
  t.mesh.positions *= kMakeHumanUnit;
  const int g = obj.find_group(kBodyGroup);
  const auto n = static_cast<size_t>(t.mesh.vertex_count());
  // Body triangles in base.obj order are the template's triangles in the same order.
  std::vector<int> body_tris;
  for (size_t k = 0; k < obj.triangle_group.size(); ++k)
    if (obj.triangle_group[k] == g) body_tris.push_back(static_cast<int>(k));
  t.texcoords = obj.texcoords;
  t.corner_texcoords.resize(static_cast<Eigen::Index>(body_tris.size()), 3);
  t.mesh.uvs.setZero(static_cast<Eigen::Index>(n), 2);
  std::vector<int> first_uv(n, -1);
  std::vector<char> seam(n, 0);
  for (size_t r = 0; r < body_tris.size(); ++r)
    for (int k = 0; k < 3; ++k) {
      const int c = obj.corner_texcoords(body_tris[r], k);
      const int v = t.mesh.triangles(static_cast<Eigen::Index>(r), k);
      if (c < 0) throw_data(src + ": a face of group 'body' has no texture coordinate");
      t.corner_texcoords(static_cast<Eigen::Index>(r), k) = c;
      int& f = first_uv[static_cast<size_t>(v)];
      if (f < 0) {
        f = c;
        t.mesh.uvs.row(v) = obj.texcoords.row(c);
      } else if (f != c && obj.texcoords.row(f) != obj.texcoords.row(c)) {
        seam[static_cast<size_t>(v)] = 1;
      }
    }
  for (size_t v = 0; v < n; ++v)
    if (seam[v]) t.seam_vertices.push_back(static_cast<int>(v));
  return t;
}

std::vector<Modifier> read_modifiers(const std::filesystem::path& dir, const std::map<std::string, std::string>& paths) {
  std::vector<Modifier> out;
  for (const char* file : {"modeling_modifiers.json", "measurement_modifiers.json", "bodyshapes_modifiers.json"}) {
    const std::filesystem::path path = dir / file;
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) continue;  // modifiers are optional conveniences
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(read_file(path));
      for (const auto& group : j) {
        const std::string gname = group.at("group").get<std::string>();
        for (const auto& m : group.at("modifiers")) {
          if (!m.contains("target") || m.contains("macrovar")) continue;  // macro-dependent ones are MakeHuman's own
          Modifier mod{gname, m.at("target").get<std::string>(), m.value("min", ""), m.value("max", "")};
          bool present = true;
          for (const auto& lt : mod.targets_for(mod.min_end.empty() ? 1.0 : -1.0)) present &= paths.count(lt.name) > 0;
          for (const auto& lt : mod.targets_for(1.0)) present &= paths.count(lt.name) > 0;
          if (present) out.push_back(std::move(mod));
        }
      }
    } catch (const nlohmann::json::exception& e) {
      throw_input(path.string() + ": malformed modifier list: " + e.what());
    }
  }
  return out;
}

}  // namespace

int Template::landmark_index(const std::string& name) const {
  for (size_t i = 0; i < landmarks.size(); ++i)
    if (landmarks[i].name == name) return static_cast<int>(i);
  return -1;
}

std::vector<LocalTarget> Modifier::targets_for(double value) const {
  if (value == 0.0) return {};
  if (min_end.empty()) return {{group + "/" + name, value}};
  return {{group + "/" + name + "-" + (value < 0 ? min_end : max_end), std::abs(value)}};
}

MakeHuman::MakeHuman(const DataLocation& location) : location_(location) {
  const std::filesystem::path obj_path = location.path / "base.obj";
  const mesh::ObjFile obj = mesh::read_obj(obj_path);
  base_ = obj.mesh.positions * kMakeHumanUnit;
  template_ = build_template(obj, obj_path.string());

  skeleton_ = read_skeleton(location.path / "rigs" / "default.mhskel", base_vertex_count());
  weights_ = read_skin_weights(location.path / "rigs" / "default_weights.mhw", skeleton_, base_vertex_count());
  const BonePositions rest = bone_positions(skeleton_, base_);
  for (size_t b = 0; b < skeleton_.bones.size(); ++b) {
    template_.rest_bone_heads[skeleton_.bones[b].name] = rest.heads.row(static_cast<Eigen::Index>(b)).transpose();
    template_.rest_bone_tails[skeleton_.bones[b].name] = rest.tails.row(static_cast<Eigen::Index>(b)).transpose();
  }
  template_.landmarks = default_landmarks(template_.vertex_count());

  const std::filesystem::path targets = location.path / "targets";
  std::error_code ec;
  if (!std::filesystem::is_directory(targets, ec)) throw_data("MakeHuman targets folder not found: " + targets.string());
  std::set<std::string> ambiguous;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(targets)) {
    if (!entry.is_regular_file() || entry.path().extension() != ".target") continue;
    const std::string rel = std::filesystem::relative(entry.path(), targets).generic_string();
    const std::string no_ext = rel.substr(0, rel.size() - 7);
    target_paths_[no_ext] = rel;
    target_paths_[rel] = rel;
    const std::string stem = entry.path().stem().string();
    if (!target_paths_.emplace(stem, rel).second && target_paths_[stem] != rel) ambiguous.insert(stem);
  }
  for (const std::string& s : ambiguous) target_paths_.erase(s);  // a bare stem must name one file
  macro_files_ = list_macro_targets(targets.string());
  modifiers_ = read_modifiers(location.path / "modifiers", target_paths_);
}

const Modifier* MakeHuman::find_modifier(const std::string& id_or_name) const {
  for (const Modifier& m : modifiers_)
    if (m.id() == id_or_name || m.name == id_or_name) return &m;
  return nullptr;
}

std::shared_ptr<const Target> MakeHuman::target(const std::string& name) {
  const auto it = target_paths_.find(name);
  if (it == target_paths_.end()) throw_data("no MakeHuman target named '" + name + "' under " + (location_.path / "targets").string());
  {
    std::lock_guard<std::mutex> lock(cache_mutex_);
    const auto c = cache_.find(it->second);
    if (c != cache_.end()) return c->second;
  }
  // Parse outside the lock so that two threads can parse different targets at once.
  auto parsed = std::make_shared<const Target>(read_target(location_.path / "targets" / it->second, base_vertex_count()));
  std::lock_guard<std::mutex> lock(cache_mutex_);
  return cache_.emplace(it->second, std::move(parsed)).first->second;
}

ComposedBody MakeHuman::compose(const MacroParameters& macro, const std::vector<LocalTarget>& locals) {
  ComposedBody body;
  body.full = base_;
  for (const WeightedTarget& wt : weigh_macro_targets(macro_files_, macro)) apply_target(*target(wt.path), wt.weight, body.full);
  for (const LocalTarget& lt : locals) {
    if (!std::isfinite(lt.weight)) throw_usage("local target '" + lt.name + "' has a weight that is not finite");
    apply_target(*target(lt.name), lt.weight, body.full);
  }
  body.bones = bone_positions(skeleton_, body.full);
  return body;
}

}  // namespace bodyspace::body
