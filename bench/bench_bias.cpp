// The bias every fit shares (issue 35): the registration's error split into the field that
// every body of a sex shares and each body's own, on people of the other generator
// (body/other_generator.h: local modifiers outside MakeHuman's shape directions, and with
// --bumps smooth skin bumps no target makes), scanned by the virtual scanner with markers.
// Each person fitted two ways, printed as three rows:
//   template:               the registration from the template (bodyspace fit);
//   parametric stage alone: MakeHuman's shape space (a PCA of --space-bodies bodies a sex of
//                           the project's own population at rest, --components components),
//                           its pose and placement fitted to the scan and markers with Ceres
//                           (match::match_scan); its time is counted in the next row's;
//   parametric:             then the registration from that body with the scan's markers
//                           (match::refine); both stages app::fit_with_makehuman_space, as
//                           bodyspace fit --prior makehuman runs them.
// The split needs at least 2 people a sex (with one, the "shared" field is that body's error).
// Stature bias: the fit's minus the truth's (negative: the fit is shorter).
// Per way and sex: the vertex error (mean, area-weighted), the shared field (the mean over the
// sex's bodies of each vertex's error, once each body's own mean shift is out; split into
// tangential and normal to the true surface), each body's own residual (what is left), the
// stature bias, the error on the vertices the scan did not see, and the time a fit.
// Usage: bench_bias [--people N (8 a sex)] [--seed S (9100)] [--bumps MIN,MAX mm (0,0)]
//                   [--pose LO,HI deg (0,5)] [--space-bodies N (150)] [--components K (30)]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "app/makehuman_space.h"
#include "bench_args.h"
#include "fit_error_split.h"
#include "app/parametric_fit.h"
#include "body/data_dir.h"
#include "body/other_generator.h"
#include "common/stopwatch.h"
#include "fit/poor_regions.h"
#include "fit/registration.h"
#include "fit/registration_cache.h"
#include "match/sampling.h"
#include "mesh/geometry.h"
#include "scan/virtual_scanner.h"

using namespace bodyspace;

namespace {
struct Fitted {
  mesh::Points positions;
  double seconds = 0;
};
struct Person {
  body::OtherPerson who;
  scan::Scan scan;
  std::map<std::string, Fitted> fits;
};

// One way's errors over one sex's people (mm), and the time a fit.
struct Split : bench::Split {
  double seconds = 0;
};
Split split(const std::vector<const Person*>& people, const std::string& way, const mesh::Triangles& tri) {
  std::vector<bench::FitAgainstTruth> fits;
  Split s;
  for (const Person* p : people) {
    fits.push_back({&p->fits.at(way).positions, &p->who.truth, &p->scan.observed});
    s.seconds += p->fits.at(way).seconds / static_cast<double>(people.size());
  }
  static_cast<bench::Split&>(s) = bench::split(fits, tri);
  return s;
}

constexpr const char* kUsage =
    "usage: bench_bias [--people N (8 a sex)] [--seed S (9100)] [--bumps MIN,MAX mm (0,0)] [--pose LO,HI deg (0,5)]\n"
    "                  [--space-bodies N (150)] [--components K (30)]\n";
const bench::Usage kArgs{"bench_bias", kUsage};
}  // namespace

static int run_bench(int people, int space_bodies, int space_components, const body::OtherPersonOptions& po);

int main(int argc, char** argv) {
  int people = 8, space_bodies = 150, space_components = 30;
  body::OtherPersonOptions po;
  po.seed = 9100;
  po.turn = false;  // one frame for the shared field (the markers place every fit)
  for (int a = 1; a < argc; a += 2) {
    const char* flag = argv[a];
    if (!std::strcmp(flag, "--help")) {
      std::printf("%s", kUsage);
      return 0;
    }
    if (a + 1 >= argc) kArgs.error(std::string(flag) + " needs a value");
    const char* value = argv[a + 1];
    if (!std::strcmp(flag, "--people")) people = static_cast<int>(kArgs.whole_number(flag, value, 1, 100000));
    else if (!std::strcmp(flag, "--seed")) {
      char* end = nullptr;
      po.seed = std::strtoull(value, &end, 10);
      if (end == value || *end != 0 || value[0] == '-') kArgs.error(std::string("--seed '") + value + "': give a whole number >= 0");
    }
    else if (!std::strcmp(flag, "--bumps")) std::tie(po.bump_min_mm, po.bump_max_mm) = kArgs.pair_of(flag, value, 0, 20);
    else if (!std::strcmp(flag, "--space-bodies")) space_bodies = static_cast<int>(kArgs.whole_number(flag, value, 2, 100000));
    else if (!std::strcmp(flag, "--components")) space_components = static_cast<int>(kArgs.whole_number(flag, value, 1, 100000));
    else if (!std::strcmp(flag, "--pose")) std::tie(po.pose_min_deg, po.pose_max_deg) = kArgs.pair_of(flag, value, 0, 30);
    else kArgs.error(std::string("unknown option '") + flag + "'");
  }
  try {
    return run_bench(people, space_bodies, space_components, po);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_bias: %s\n", e.what());
    return 1;
  }
}

static int run_bench(int people, int space_bodies, int space_components, const body::OtherPersonOptions& po) {
  body::MakeHuman mh(body::find_makehuman_data());
  const auto& tmpl = mh.body_template();
  const mesh::Triangles& tri = tmpl.mesh.triangles;
  // MakeHuman's shape space a sex, as `fit --prior makehuman` has it (app/makehuman_space.h):
  // built once here, read back by every fit below.
  const app::MakeHumanSpaceOptions space{space_bodies, space_components};
  SteadyTime tm = now();
  for (char sex : {'F', 'M'}) app::makehuman_space(mh, sex, space);
  std::printf("MakeHuman's shape space: %d bodies a sex of the project's population, %d components, %.1f s\n", space_bodies, space_components,
              seconds_since(tm));
  const fit::RegistrationTemplate rt{tmpl.mesh.positions, tri, tmpl.landmarks, fit::default_poor_regions(mh)};
  fit::RegistrationCache::Lease full = fit::RegistrationCache::process().acquire(rt, fit::FitOptions{});
  std::printf("people of the other generator (seed %llu), %d a sex, pose %.0f-%.0f degrees, bumps %.0f-%.0f mm\n",
              static_cast<unsigned long long>(po.seed), people, po.pose_min_deg, po.pose_max_deg, po.bump_min_mm, po.bump_max_mm);

  std::vector<Person> all;
  std::map<char, int> per_sex;
  for (int i = 0; static_cast<int>(all.size()) < 2 * people && i < 100 * people; ++i) {
    Person p;
    p.who = body::draw_other_person(mh, po, i);
    if (per_sex[p.who.sex] >= people) continue;
    ++per_sex[p.who.sex];
    scan::ScanOptions so;
    so.set_seed(po.seed + 77 + static_cast<std::uint64_t>(i));
    p.scan = scan::scan_body(p.who.truth, tmpl, scan::ScanTexture::checkerboard(), so);
    SteadyTime t0 = now();
    p.fits["template"] = {full->fit(p.scan.mesh, p.scan.markers).positions, seconds_since(t0)};
    const app::ParametricFit para = app::fit_with_makehuman_space(mh, rt, fit::FitOptions{}, p.scan.mesh, p.scan.markers, p.who.sex, {}, space);
    p.fits["parametric"] = {para.registration.positions, para.seconds};
    p.fits["parametric stage alone"] = {para.start, 0};
    const auto err = [&](const std::string& w) { return 1000 * (p.fits[w].positions - p.who.truth).rowwise().norm().mean(); };
    std::printf("  %c %2d (pose %4.1f, bumps %.1f mm): template %.2f mm %.1f s | parametric stage %.2f | parametric %.2f mm %.1f s\n", p.who.sex, i,
                p.who.pose_max_deg, p.who.bump_mm, err("template"), p.fits["template"].seconds, err("parametric stage alone"),
                err("parametric"), p.fits["parametric"].seconds);
    std::fflush(stdout);
    all.push_back(std::move(p));
  }
  std::printf("%-24s %3s %7s %7s %7s %7s %7s %7s %8s %7s %6s\n", "way", "sex", "error", "area", "field", "tang", "normal", "own", "stature", "unseen", "s");
  for (const std::string way : {"template", "parametric stage alone", "parametric"})
    for (char sex : {'F', 'M'}) {
      std::vector<const Person*> group;
      for (const Person& p : all)
        if (p.who.sex == sex) group.push_back(&p);
      if (group.empty()) continue;
      const Split s = split(group, way, tri);
      std::printf("%-24s %3c %7.2f %7.2f %7.2f %7.2f %7.2f %7.2f %+8.2f %7.2f %6.2f\n", way.c_str(), sex, s.error, s.area, s.field,
                  s.field_tangential, s.field_normal, s.own, s.stature_bias, s.unseen, s.seconds);
    }
  std::printf("(mm; error: mean over vertices, area: weighted by area; field: shared by the sex's bodies; own: each body's "
              "residual once the field and its own shift are out; unseen: the vertices the scan did not see)\n");
  return 0;
}
