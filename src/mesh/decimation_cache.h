// A template's decimation, remembered between runs (common/cache_folder.h): the registration's
// low resolution is the template decimated once, 0.33 s of OpenMesh's quadric collapses that
// every `bodyspace fit` of the same template paid again (measured). The entry is keyed by
// the mesh's bytes and the target, and read back exactly as decimate() made it.
#pragma once
#include <filesystem>

#include "mesh/decimate.h"

namespace bodyspace::mesh {

/// decimate(positions, triangles, target), read from `folder` when an entry for exactly this
/// mesh and target is there and whole, else made and written there (atomically; a folder that
/// cannot be written is no error). An empty folder: decimate() alone.
/// \throw as decimate().
DecimationResult cached_decimate(const Points& positions, const Triangles& triangles, int target_vertices,
                                 const std::filesystem::path& folder);

/// The entry's file for this mesh and target in `folder`.
std::filesystem::path decimation_cache_entry(const Points& positions, const Triangles& triangles, int target_vertices,
                                             const std::filesystem::path& folder);

}  // namespace bodyspace::mesh
