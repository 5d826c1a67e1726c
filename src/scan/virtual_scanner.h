// The virtual whole-body scanner: a body in template topology in, a CAESAR-like range scan
// out (one oriented triangle mesh with holes where nothing was seen, per-vertex confidence
// and colour), with markers placed as an operator would.
#pragma once
#include <string>
#include <vector>

#include "body/makehuman.h"
#include "mesh/mesh.h"
#include "scan/coverage.h"
#include "scan/markers.h"
#include "scan/range_scan.h"
#include "scan/texture.h"
#include "scan/tsdf_volume.h"

namespace bodyspace::scan {

struct ScanOptions {
  HeadOptions heads;              ///< 4 heads at 45/135/225/315 deg, 1.35 m, 2 mm, 78 deg, 1 mm noise
  FusionOptions fusion;           ///< 3.5 mm voxels
  MarkerOptions markers;          ///< 5 mm placement noise, none dropped
  bool bridge = false;            ///< add a spurious strip of triangles between the inner thighs
  /// The heads see the smooth skin the body's mesh stands for (mesh/smooth_surface.h), each
  /// triangle's patch cut into skin_segments^2 facets (3: facets of 2-3 mm, whose sag is
  /// hundredths of a millimetre); 1 scans the flat facets themselves.
  int skin_segments = 3;
  int min_component_triangles = 200;  ///< smaller disconnected pieces are noise and are removed
  int threads = 0;                ///< 0: one per core

  /// Sets every seed from one (heads, markers).
  void set_seed(std::uint64_t seed);
  /// \throw Error(usage) naming the option out of range.
  void validate() const;
};

struct HeadStats {
  double angle_deg = 0;
  int rays = 0, measured = 0, grazing_dropped = 0;
};

struct ScanStats {
  std::vector<HeadStats> heads;
  int vertices = 0, triangles = 0;
  int boundary_loops = 0;
  double boundary_length_m = 0;
  int removed_components = 0;
  int filled_pinholes = 0;       ///< fusion pinholes closed in seen regions
  int non_manifold_removed = 0;  ///< triangles dropped from edges of 3+ triangles
  int bridge_triangles = 0;
  std::vector<RegionCoverage> regions;  ///< how much of each blind region the scan missed
  double observed_fraction = 0;         ///< of the body's vertices
  double seconds = 0;
};

struct Scan {
  mesh::Mesh mesh;                ///< positions, triangles, normals, confidence, colours
  std::vector<Marker> markers;
  ScanStats stats;
  std::vector<bool> observed;     ///< per body vertex: seen by the scan (for scoring)
};

/// The body as a person stands on the scanner's floor: turned by `turn_deg` about the vertical
/// axis (+Y) through the origin, then shifted by (x, z) metres.
mesh::Points place_body(const mesh::Points& body, double turn_deg, double x, double z);

/// Scans `body` (positions in the template's topology).
/// \throw Error(input) when `body` does not have the template's vertex count;
///        Error(usage) for options out of range.
Scan scan_body(const mesh::Points& body, const body::Template& tmpl, const ScanTexture& texture,
               const ScanOptions& options);

}  // namespace bodyspace::scan
