// glTF 2.0 binary (.glb) of a body that an animation package imports ready to pose: the
// mesh with normals and UVs (vertices split where the UV map has seams), an optional base
// colour texture, the skeleton as a node hierarchy with inverse bind matrices, and the skin
// weights (the four largest a vertex, renormalised). Written with tinygltf.
#pragma once
#include <filesystem>
#include <string>

#include "body/makehuman.h"
#include "body/skeleton.h"
#include "mesh/mesh.h"

namespace bodyspace::transfer {

struct GltfBody {
  mesh::Points positions;          ///< template topology, metres
  mesh::Triangles triangles;
  mesh::Uvs texcoords;             ///< UV table (empty: no UVs)
  mesh::Triangles corner_texcoords;  ///< per triangle corner, into texcoords (empty: texcoords are per vertex)
  std::string texture_png;         ///< PNG bytes of the base colour texture (empty: none)
  const body::Skeleton* skeleton = nullptr;  ///< null: no skin
  body::BonePositions bones;       ///< the body's own bones (rest pose)
  const body::SkinWeights* weights = nullptr;
};

/// A body of the MakeHuman template, ready for write_glb: its UVs (seam-exact), the
/// template's skeleton with joints regressed from this body, and the template's skin weights.
/// \throw Error(usage) when the body is not in template topology.
GltfBody makehuman_gltf_body(const body::MakeHuman& model, const mesh::Points& positions, std::string texture_png = {});

/// \throw Error(usage) when the parts disagree (counts), Error(input) when the file cannot
/// be written.
void write_glb(const GltfBody& body, const std::filesystem::path& out);

}  // namespace bodyspace::transfer
