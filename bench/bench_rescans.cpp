// Repeatability over rescans (issue 35, point 5): each person of the other generator
// (body/other_generator.h) scanned three times, as a person stepping back onto a scanner is:
// new scanner seeds, turned 0, +25 and -35 degrees about the vertical. Each scan fitted with
// its markers from the template (`bodyspace fit`) and with MakeHuman's shape space first
// (`fit --prior makehuman`); each fit turned back by its scan's turn and rigidly aligned to the
// person's first (Kabsch), then per person:
//   spread: each vertex's RMS distance from the three fits' mean, averaged over the vertices;
//   each measurement's SD over the three fits (the 26 of the set, on the turned-back fits).
// Printed per way: the spread (mean over people), each measurement's SD (RMS over people) with
// issue 35's target (2 mm heights, breadths and lengths; 3 mm girths), and how many meet it.
// Usage: bench_rescans [--people N (4 a sex)] [--seed S (9700)] [--pose LO,HI deg (0,5)]
#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "anthropometry/definitions.h"
#include "anthropometry/measurer.h"
#include "app/makehuman_space.h"
#include "app/parametric_fit.h"
#include "body/data_dir.h"
#include "body/other_generator.h"
#include "common/stopwatch.h"
#include "fit/poor_regions.h"
#include "fit/registration.h"
#include "fit/registration_cache.h"
#include "scan/virtual_scanner.h"
#include "bench_args.h"

using namespace bodyspace;

namespace {
constexpr double kTurnsDeg[3] = {0, 25, -35};

Eigen::Matrix3d turn_about_vertical(double deg) { return Eigen::AngleAxisd(deg * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix(); }

// `body` rigidly moved onto `onto` (same topology): the rotation and translation of least squares.
mesh::Points aligned(const mesh::Points& body, const mesh::Points& onto) {
  const Eigen::RowVector3d a = body.colwise().mean(), b = onto.colwise().mean();
  const Eigen::Matrix3d h = (body.rowwise() - a).transpose() * (onto.rowwise() - b);
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1 : 1;
  const Eigen::Matrix3d r = svd.matrixV() * d * svd.matrixU().transpose();
  return ((body.rowwise() - a) * r.transpose()).rowwise() + b;
}

double spread_mm(const std::vector<mesh::Points>& fits) {
  mesh::Points mean = mesh::Points::Zero(fits[0].rows(), 3);
  for (const auto& f : fits) mean += f / static_cast<double>(fits.size());
  Eigen::VectorXd sq = Eigen::VectorXd::Zero(mean.rows());
  for (const auto& f : fits) sq += (f - mean).rowwise().squaredNorm() / static_cast<double>(fits.size());
  return 1000 * sq.cwiseSqrt().mean();
}

struct Way {
  std::vector<double> spreads;
  std::vector<std::vector<double>> sds;  // per person, per measurement (m)
};

const bench::Usage kArgs{"bench_rescans", "usage: bench_rescans [--people N (4 a sex)] [--seed S (9700)] [--pose LO,HI deg (0,5)]\n"};
}  // namespace

int main(int argc, char** argv) {
  int people = 4;
  body::OtherPersonOptions po;
  po.seed = 9700;
  po.turn = false;  // the rescans' turns are the bench's own
  for (int a = 1; a < argc; a += 2) {
    const char* flag = argv[a];
    if (a + 1 >= argc) kArgs.error(std::string(flag) + " needs a value");
    const char* value = argv[a + 1];
    if (!std::strcmp(flag, "--people")) people = static_cast<int>(kArgs.whole_number(flag, value, 1, 1000));
    else if (!std::strcmp(flag, "--seed")) po.seed = static_cast<std::uint64_t>(kArgs.whole_number(flag, value, 0, 1000000000));
    else if (!std::strcmp(flag, "--pose")) std::tie(po.pose_min_deg, po.pose_max_deg) = kArgs.pair_of(flag, value, 0, 30);
    else kArgs.error(std::string("unknown option '") + flag + "'");
  }
  try {
    body::MakeHuman mh(body::find_makehuman_data());
    const auto& tmpl = mh.body_template();
    const mesh::Triangles& tri = tmpl.mesh.triangles;
    const fit::RegistrationTemplate rt{tmpl.mesh.positions, tri, tmpl.landmarks, fit::default_poor_regions(mh)};
    fit::RegistrationCache::Lease full = fit::RegistrationCache::process().acquire(rt, fit::FitOptions{});
    const anthropometry::Measurer measurer = anthropometry::makehuman_measurer(tri, tmpl.landmarks);
    const auto& definitions = anthropometry::default_definitions();
    std::map<std::string, Way> ways;
    std::map<char, int> per_sex;
    std::printf("people of the other generator (seed %llu), %d a sex, pose %.0f-%.0f degrees; three scans each, turned 0, +25, -35\n",
                static_cast<unsigned long long>(po.seed), people, po.pose_min_deg, po.pose_max_deg);
    for (int i = 0; per_sex['F'] + per_sex['M'] < 2 * people && i < 100 * people; ++i) {
      const body::OtherPerson who = body::draw_other_person(mh, po, i);
      if (per_sex[who.sex] >= people) continue;
      ++per_sex[who.sex];
      std::map<std::string, std::vector<mesh::Points>> fits;
      const SteadyTime t0 = now();
      for (int k = 0; k < 3; ++k) {
        const Eigen::Matrix3d turn = turn_about_vertical(kTurnsDeg[k]);
        const mesh::Points turned = who.truth * turn.transpose();
        scan::ScanOptions so;
        so.set_seed(po.seed + 1000 * static_cast<std::uint64_t>(i) + 31 * static_cast<std::uint64_t>(k) + 5);
        const scan::Scan s = scan::scan_body(turned, tmpl, scan::ScanTexture::checkerboard(), so);
        const mesh::Points from_template = full->fit(s.mesh, s.markers).positions;
        const mesh::Points with_prior =
            app::fit_with_makehuman_space(mh, rt, fit::FitOptions{}, s.mesh, s.markers, who.sex).registration.positions;
        fits["template"].push_back(from_template * turn);  // turned back
        fits["makehuman prior"].push_back(with_prior * turn);
      }
      for (auto& [way, f] : fits) {
        for (int k = 1; k < 3; ++k) f[static_cast<size_t>(k)] = aligned(f[static_cast<size_t>(k)], f[0]);
        ways[way].spreads.push_back(spread_mm(f));
        std::vector<std::vector<double>> m;
        for (const auto& body : f) m.push_back(measurer.measure_all(body));
        std::vector<double> sd(definitions.size(), 0);
        for (size_t d = 0; d < definitions.size(); ++d) {
          double mean = 0, sq = 0;
          for (const auto& v : m) mean += v[d] / 3;
          for (const auto& v : m) sq += (v[d] - mean) * (v[d] - mean) / 2;
          sd[d] = std::sqrt(sq);
        }
        ways[way].sds.push_back(sd);
      }
      std::printf("  %c %2d: spread template %.2f mm, MakeHuman prior %.2f mm (%.0f s)\n", who.sex, i, ways["template"].spreads.back(),
                  ways["makehuman prior"].spreads.back(), seconds_since(t0));
      std::fflush(stdout);
    }
    std::printf("%-22s %10s %10s %8s\n", "measurement", "template", "prior", "target");
    std::map<std::string, int> meeting;
    for (size_t d = 0; d < definitions.size(); ++d) {
      const double target = definitions[d].kind == anthropometry::MeasurementKind::girth ? 3 : 2;
      std::printf("%-22s", definitions[d].name.c_str());
      for (const std::string way : {"template", "makehuman prior"}) {
        double sq = 0;
        for (const auto& sd : ways[way].sds) sq += sd[d] * sd[d] / static_cast<double>(ways[way].sds.size());
        const double rms_mm = 1000 * std::sqrt(sq);
        meeting[way] += std::isfinite(rms_mm) && rms_mm <= target;
        std::printf(" %10.2f", rms_mm);
      }
      std::printf(" %8.0f\n", target);
    }
    for (const std::string way : {"template", "makehuman prior"}) {
      double spread = 0;
      for (double s : ways[way].spreads) spread += s / static_cast<double>(ways[way].spreads.size());
      std::printf("%s: vertex spread %.2f mm (target 1.5); %d of %zu measurements' SD within the target\n", way.c_str(), spread, meeting[way],
                  definitions.size());
    }
    std::printf("(SD over a person's three rescans, RMS over the people; spread: each vertex's RMS distance from the three fits' mean)\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_rescans: %s\n", e.what());
    return 1;
  }
  return 0;
}
