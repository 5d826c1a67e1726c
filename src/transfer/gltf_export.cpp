#include "transfer/gltf_export.h"

#include <algorithm>
#include <cstring>
#include <map>

#include <tiny_gltf.h>

#include "common/errors.h"
#include "common/file_util.h"
#include "mesh/geometry.h"
#include "transfer/repose.h"

namespace bodyspace::transfer {
namespace {

// Appends bytes to the one buffer, 4-byte aligned, as a buffer view; returns its index.
int add_view(tinygltf::Model& m, const void* data, std::size_t bytes, int target) {
  auto& buf = m.buffers[0].data;
  while (buf.size() % 4) buf.push_back(0);
  const std::size_t offset = buf.size();
  buf.resize(offset + bytes);
  std::memcpy(buf.data() + offset, data, bytes);
  tinygltf::BufferView v;
  v.buffer = 0;
  v.byteOffset = offset;
  v.byteLength = bytes;
  if (target) v.target = target;
  m.bufferViews.push_back(v);
  return static_cast<int>(m.bufferViews.size()) - 1;
}

int add_accessor(tinygltf::Model& m, int view, int component, int type, std::size_t count, std::vector<double> min = {},
                 std::vector<double> max = {}) {
  tinygltf::Accessor a;
  a.bufferView = view;
  a.componentType = component;
  a.type = type;
  a.count = count;
  a.minValues = std::move(min);
  a.maxValues = std::move(max);
  m.accessors.push_back(a);
  return static_cast<int>(m.accessors.size()) - 1;
}

}  // namespace

GltfBody makehuman_gltf_body(const body::MakeHuman& model, const mesh::Points& positions, std::string texture_png) {
  const auto& t = model.body_template();
  if (positions.rows() != t.vertex_count())
    throw_usage("the body has " + std::to_string(positions.rows()) + " vertices; the template has " + std::to_string(t.vertex_count()) +
                " (only bodies in template topology can be exported with the skeleton)");
  GltfBody g;
  g.positions = positions;
  g.triangles = t.mesh.triangles;
  g.texcoords = t.texcoords;
  g.corner_texcoords = t.corner_texcoords;
  g.texture_png = std::move(texture_png);
  g.skeleton = &model.skeleton();
  g.bones = body_bones(model.skeleton(), default_joint_regressor(), positions);
  g.weights = &model.skin_weights();
  return g;
}

namespace {

void check_gltf_body(const GltfBody& body) {
  const auto n = body.positions.rows();
  if (body.triangles.rows() == 0) throw_usage("glTF export: the body has no triangles");
  if (body.triangles.maxCoeff() >= n) throw_usage("glTF export: a triangle names a vertex the body lacks");
  const bool corner_uvs = body.corner_texcoords.rows() > 0;
  if (corner_uvs && body.corner_texcoords.rows() != body.triangles.rows()) throw_usage("glTF export: UV corners and triangles differ in count");
  if (!corner_uvs && body.texcoords.rows() && body.texcoords.rows() != n) throw_usage("glTF export: one UV a vertex is needed");
  if (body.skeleton && (!body.weights || body.bones.heads.rows() != static_cast<Eigen::Index>(body.skeleton->bones.size())))
    throw_usage("glTF export: a skeleton needs its bones and skin weights");
}

// Output vertices: one per (vertex, UV) pair, so that seams keep both sides' UVs.
struct SeamSplit {
  std::vector<int> source;              // output vertex -> body vertex
  std::vector<int> uv_of;               // output vertex -> texcoord row
  std::vector<std::uint32_t> indices;   // 3 a triangle, on the output vertices
};

SeamSplit split_at_uv_seams(const GltfBody& body) {
  const bool corner_uvs = body.corner_texcoords.rows() > 0;
  SeamSplit out;
  out.indices.resize(static_cast<std::size_t>(3 * body.triangles.rows()));
  std::map<std::pair<int, int>, int> made;
  for (Eigen::Index t = 0; t < body.triangles.rows(); ++t)
    for (int c = 0; c < 3; ++c) {
      const int v = body.triangles(t, c), uv = corner_uvs ? body.corner_texcoords(t, c) : v;
      auto [it, fresh] = made.try_emplace({v, uv}, static_cast<int>(out.source.size()));
      if (fresh) out.source.push_back(v), out.uv_of.push_back(uv);
      out.indices[static_cast<std::size_t>(3 * t + c)] = static_cast<std::uint32_t>(it->second);
    }
  return out;
}

// POSITION (with its bounds, which glTF requires), NORMAL, TEXCOORD_0 when the body has UVs,
// and the indices, in that order in the buffer. Returns whether UVs were written.
bool add_geometry(tinygltf::Model& g, const GltfBody& body, const SeamSplit& split, tinygltf::Primitive& prim) {
  const std::size_t m = split.source.size();
  const mesh::Points normals = mesh::vertex_normals(body.positions, body.triangles);
  std::vector<float> pos(3 * m), nor(3 * m), uv;
  std::vector<double> lo(3, 1e300), hi(3, -1e300);
  for (std::size_t i = 0; i < m; ++i)
    for (int c = 0; c < 3; ++c) {
      pos[3 * i + c] = static_cast<float>(body.positions(split.source[i], c));
      nor[3 * i + c] = static_cast<float>(normals(split.source[i], c));
      lo[c] = std::min(lo[c], static_cast<double>(pos[3 * i + c]));
      hi[c] = std::max(hi[c], static_cast<double>(pos[3 * i + c]));
    }
  const bool has_uv = body.texcoords.rows() > 0;
  if (has_uv) {
    uv.resize(2 * m);
    for (std::size_t i = 0; i < m; ++i) {
      uv[2 * i] = static_cast<float>(body.texcoords(split.uv_of[i], 0));
      uv[2 * i + 1] = static_cast<float>(1.0 - body.texcoords(split.uv_of[i], 1));  // glTF's v runs down the image
    }
  }
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  prim.attributes["POSITION"] = add_accessor(g, add_view(g, pos.data(), 4 * pos.size(), TINYGLTF_TARGET_ARRAY_BUFFER),
                                             TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, m, lo, hi);
  prim.attributes["NORMAL"] = add_accessor(g, add_view(g, nor.data(), 4 * nor.size(), TINYGLTF_TARGET_ARRAY_BUFFER),
                                           TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, m);
  if (has_uv)
    prim.attributes["TEXCOORD_0"] = add_accessor(g, add_view(g, uv.data(), 4 * uv.size(), TINYGLTF_TARGET_ARRAY_BUFFER),
                                                 TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC2, m);
  const auto& indices = split.indices;
  prim.indices = add_accessor(g, add_view(g, indices.data(), 4 * indices.size(), TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER),
                              TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR, indices.size());
  return has_uv;
}

// The one material, "skin": the PNG texture when there is one and UVs to map it, else a flat
// skin tone.
void add_skin_material(tinygltf::Model& g, const GltfBody& body, bool has_uv) {
  tinygltf::Material mat;
  mat.name = "skin";
  mat.pbrMetallicRoughness.metallicFactor = 0;
  mat.pbrMetallicRoughness.roughnessFactor = 0.8;
  if (!body.texture_png.empty() && has_uv) {
    tinygltf::Image img;
    img.mimeType = "image/png";
    img.bufferView = add_view(g, body.texture_png.data(), body.texture_png.size(), 0);
    g.images.push_back(img);
    tinygltf::Sampler smp;
    smp.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
    smp.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
    g.samplers.push_back(smp);
    tinygltf::Texture tex;
    tex.source = 0;
    tex.sampler = 0;
    g.textures.push_back(tex);
    mat.pbrMetallicRoughness.baseColorTexture.index = 0;
  } else {
    mat.pbrMetallicRoughness.baseColorFactor = {0.80, 0.62, 0.52, 1.0};
  }
  g.materials.push_back(mat);
}

constexpr int kFirstJointNode = 1;  // node 0 is the mesh

// One node per bone, at its head relative to its parent's, and the skin's joints and inverse
// bind matrices. The bind pose has no rotations: the inverse bind matrix undoes the head's
// position.
std::vector<tinygltf::Node> add_joints(tinygltf::Model& g, const GltfBody& body, tinygltf::Skin& skin) {
  const auto& sk = *body.skeleton;
  std::vector<float> ibm;
  std::vector<tinygltf::Node> joints(sk.bones.size());
  for (std::size_t b = 0; b < sk.bones.size(); ++b) {
    const Eigen::Vector3d h = body.bones.heads.row(static_cast<Eigen::Index>(b)).transpose();
    const int p = sk.bones[b].parent;
    const Eigen::Vector3d ph = p < 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(body.bones.heads.row(p).transpose());
    joints[b].name = sk.bones[b].name;
    joints[b].translation = {h.x() - ph.x(), h.y() - ph.y(), h.z() - ph.z()};
    if (p >= 0) joints[static_cast<std::size_t>(p)].children.push_back(kFirstJointNode + static_cast<int>(b));
    skin.joints.push_back(kFirstJointNode + static_cast<int>(b));
    const float m16[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, static_cast<float>(-h.x()), static_cast<float>(-h.y()), static_cast<float>(-h.z()), 1};
    ibm.insert(ibm.end(), m16, m16 + 16);
  }
  skin.inverseBindMatrices = add_accessor(g, add_view(g, ibm.data(), 4 * ibm.size(), 0), TINYGLTF_COMPONENT_TYPE_FLOAT,
                                          TINYGLTF_TYPE_MAT4, sk.bones.size());
  return joints;
}

// JOINTS_0 and WEIGHTS_0: the four largest weights a vertex, renormalised; a vertex without
// any follows the root.
void add_joint_weights(tinygltf::Model& g, const body::SkinWeights& w, const std::vector<int>& source, tinygltf::Primitive& prim) {
  const std::size_t m = source.size();
  std::vector<std::uint16_t> jidx(4 * m, 0);
  std::vector<float> jw(4 * m, 0);
  for (std::size_t i = 0; i < m; ++i) {
    const int v = source[i];
    std::vector<std::pair<double, int>> infl;
    if (v < w.vertex_count())
      for (int k = w.offsets[static_cast<std::size_t>(v)]; k < w.offsets[static_cast<std::size_t>(v) + 1]; ++k)
        infl.emplace_back(w.weight[static_cast<std::size_t>(k)], w.bone[static_cast<std::size_t>(k)]);
    std::sort(infl.begin(), infl.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    if (infl.size() > 4) infl.resize(4);
    double sum = 0;
    for (const auto& [wt, b] : infl) sum += wt;
    if (infl.empty() || sum <= 0) infl = {{1.0, 0}}, sum = 1;
    float total = 0;
    for (std::size_t k = 0; k < infl.size(); ++k) {
      jidx[4 * i + k] = static_cast<std::uint16_t>(infl[k].second);
      jw[4 * i + k] = static_cast<float>(infl[k].first / sum);
      total += jw[4 * i + k];
    }
    jw[4 * i] += 1.0f - total;  // exactly one in float, as validators check
  }
  prim.attributes["JOINTS_0"] = add_accessor(g, add_view(g, jidx.data(), 2 * jidx.size(), TINYGLTF_TARGET_ARRAY_BUFFER),
                                             TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, TINYGLTF_TYPE_VEC4, m);
  prim.attributes["WEIGHTS_0"] = add_accessor(g, add_view(g, jw.data(), 4 * jw.size(), TINYGLTF_TARGET_ARRAY_BUFFER),
                                              TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4, m);
}

// The skeleton: the skin, the mesh node skinned by it, the joint nodes after it, and the
// scene's roots (the mesh, then each root bone).
void add_skeleton(tinygltf::Model& g, const GltfBody& body, const std::vector<int>& source, tinygltf::Node& mesh_node,
                  tinygltf::Scene& scene) {
  const auto& sk = *body.skeleton;
  tinygltf::Skin skin;
  const std::vector<tinygltf::Node> joints = add_joints(g, body, skin);
  add_joint_weights(g, *body.weights, source, g.meshes[0].primitives[0]);
  for (std::size_t b = 0; b < sk.bones.size(); ++b)
    if (sk.bones[b].parent < 0) skin.skeleton = kFirstJointNode + static_cast<int>(b);
  g.skins.push_back(skin);
  mesh_node.skin = 0;
  g.nodes.push_back(mesh_node);
  for (const auto& j : joints) g.nodes.push_back(j);
  scene.nodes.push_back(0);
  for (std::size_t b = 0; b < sk.bones.size(); ++b)
    if (sk.bones[b].parent < 0) scene.nodes.push_back(kFirstJointNode + static_cast<int>(b));
}

}  // namespace

void write_glb(const GltfBody& body, const std::filesystem::path& out) {
  check_gltf_body(body);
  const SeamSplit split = split_at_uv_seams(body);

  tinygltf::Model g;
  g.asset.version = "2.0";
  g.asset.generator = "bodyspace";
  g.buffers.resize(1);
  tinygltf::Primitive prim;
  const bool has_uv = add_geometry(g, body, split, prim);
  add_skin_material(g, body, has_uv);
  prim.material = 0;

  tinygltf::Mesh gm;
  gm.name = "body";
  gm.primitives.push_back(prim);
  g.meshes.push_back(gm);
  tinygltf::Scene scene;
  tinygltf::Node mesh_node;
  mesh_node.name = "body";
  mesh_node.mesh = 0;
  if (body.skeleton) {
    add_skeleton(g, body, split.source, mesh_node, scene);
  } else {
    g.nodes.push_back(mesh_node);
    scene.nodes.push_back(0);
  }
  g.scenes.push_back(scene);
  g.defaultScene = 0;

  tinygltf::TinyGLTF writer;
  std::ostringstream bytes;
  if (!writer.WriteGltfSceneToStream(&g, bytes, false, true)) throw_input(out.string() + ": writing glTF failed");
  write_file_atomic(out, bytes.str());
}

}  // namespace bodyspace::transfer
