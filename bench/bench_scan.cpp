// How long the virtual scanner takes for an adult (defaults: 4 heads, 2 mm rays, 4 mm
// fusion voxels), split into its stages, with the size of what it makes.
#include <chrono>
#include <cstdio>

#include "body/data_dir.h"
#include "body/population.h"
#include "scan/score.h"
#include "scan/virtual_scanner.h"
#include "spatial/triangle_bvh.h"

using namespace bodyspace;

int main() {
  body::MakeHuman model(body::find_makehuman_data());
  for (int i = 0; i < 3; ++i) {
    body::PopulationOptions po;
    po.seed = 100 + static_cast<std::uint64_t>(i);
    body::Person p = body::draw_person(po, 0);
    const mesh::Points b = body::realise_person(model, p);
    scan::ScanOptions o;
    o.set_seed(1);
    const auto t0 = std::chrono::steady_clock::now();
    const scan::Scan s = scan::scan_body(b, model.body_template(), scan::ScanTexture::checkerboard(), o);
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    long rays = 0, hits = 0;
    for (const auto& h : s.stats.heads) rays += h.rays, hits += h.measured;
    std::printf("scan %s (%c, %.2f m): %.2f s; %ld rays, %ld measured; %d vertices, %d triangles, %d holes\n", p.id.c_str(), p.sex,
                p.measured.stature_m, secs, rays, hits, s.stats.vertices, s.stats.triangles, s.stats.boundary_loops);
    // The baseline any registration must beat: the neutral template taken as the fit.
    const spatial::TriangleBvh scan_bvh(s.mesh.positions, s.mesh.triangles);
    const auto base = scan::score_fit(model.body_template().mesh.positions, b, s.observed, scan_bvh);
    std::printf("  no-fit baseline (neutral template): mean %.1f mm, p95 %.1f mm (seen %.1f, holes %.1f); to scan p95 %.1f mm\n",
                base.all.mean_mm, base.all.p95_mm, base.seen.mean_mm, base.holes.mean_mm, base.to_scan.p95_mm);
  }
  return 0;
}
