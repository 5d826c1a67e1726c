// Coregistration against the truth (issue 35, `bodyspace db register`): people of the other
// generator (body/other_generator.h: local modifiers outside MakeHuman's shape directions, and
// with --bumps smooth skin bumps no target makes) are scanned by the virtual scanner with
// markers, written as files and imported as a user imports them (from the template, or with
// --prior makehuman), then rounds of coregistration run on that database. After the import and
// after each round, the newest fits against the truth, per sex (bench/fit_error_split.h: the
// vertex error, the field every body of the sex shares, each body's own residual, the stature
// bias, the unseen vertices), with the round's own report (movement, area distortion) and time.
// Usage: bench_coregistration [--people N (16 a sex)] [--seed S (9400)] [--rounds R (3)]
//          [--components K (10)] [--prior template|makehuman] [--bumps MIN,MAX mm (0,0)]
//          [--pose LO,HI deg (0,5)] [--jobs J (2)]
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <unistd.h>

#include "app/coregistration.h"
#include "app/export.h"
#include "app/import.h"
#include "app/template_record.h"
#include "body/data_dir.h"
#include "body/other_generator.h"
#include "common/file_util.h"
#include "common/stopwatch.h"
#include "bench_args.h"
#include "fit_error_split.h"
#include "scan/scan_files.h"
#include "store/catalogue.h"
#include "store/database.h"

using namespace bodyspace;

namespace {
struct Person {
  std::string id;
  body::OtherPerson who;
  std::vector<bool> observed;
};

struct Settings {
  int people = 16, rounds = 3, components = 10, jobs = 2;
  bool makehuman_prior = false;
  body::OtherPersonOptions person;
};

constexpr const char* kUsage =
    "usage: bench_coregistration [--people N (16 a sex)] [--seed S (9400)] [--rounds R (3)] [--components K (10)]\n"
    "                            [--prior template|makehuman] [--bumps MIN,MAX mm (0,0)] [--pose LO,HI deg (0,5)] [--jobs J (2)]\n";
const bench::Usage kArgs{"bench_coregistration", kUsage};

Settings parse(int argc, char** argv) {
  Settings s;
  s.person.seed = 9400;
  s.person.turn = false;  // one frame for the shared field (the markers place every fit)
  for (int a = 1; a < argc; a += 2) {
    const char* flag = argv[a];
    if (!std::strcmp(flag, "--help")) {
      std::printf("%s", kUsage);
      std::exit(0);
    }
    if (a + 1 >= argc) kArgs.error(std::string(flag) + " needs a value");
    const char* value = argv[a + 1];
    if (!std::strcmp(flag, "--people")) s.people = static_cast<int>(kArgs.whole_number(flag, value, 2, 1000000000));
    else if (!std::strcmp(flag, "--seed")) s.person.seed = static_cast<std::uint64_t>(kArgs.whole_number(flag, value, 0, 1000000000));
    else if (!std::strcmp(flag, "--rounds")) s.rounds = static_cast<int>(kArgs.whole_number(flag, value, 1, 1000000000));
    else if (!std::strcmp(flag, "--components")) s.components = static_cast<int>(kArgs.whole_number(flag, value, 1, 1000000000));
    else if (!std::strcmp(flag, "--jobs")) s.jobs = static_cast<int>(kArgs.whole_number(flag, value, 1, 1000000000));
    else if (!std::strcmp(flag, "--bumps")) std::tie(s.person.bump_min_mm, s.person.bump_max_mm) = kArgs.pair_of(flag, value, 0, 20);
    else if (!std::strcmp(flag, "--pose")) std::tie(s.person.pose_min_deg, s.person.pose_max_deg) = kArgs.pair_of(flag, value, 0, 30);
    else if (!std::strcmp(flag, "--prior")) {
      if (std::strcmp(value, "template") && std::strcmp(value, "makehuman")) kArgs.error("--prior is template or makehuman");
      s.makehuman_prior = !std::strcmp(value, "makehuman");
    } else kArgs.error(std::string("unknown option '") + flag + "'");
  }
  return s;
}

// The people, their scans written under `dir`, and the import's manifest.
std::vector<Person> scan_people(body::MakeHuman& mh, const Settings& s, const std::filesystem::path& dir) {
  std::vector<Person> out;
  std::map<char, int> per_sex;
  std::string manifest = "subject,sex,age_years,height_m,weight_kg,scan,markers\n";
  for (int i = 0; static_cast<int>(out.size()) < 2 * s.people && i < 100 * s.people; ++i) {
    Person p;
    p.who = body::draw_other_person(mh, s.person, i);
    if (per_sex[p.who.sex] >= s.people) continue;
    ++per_sex[p.who.sex];
    p.id = std::string(1, p.who.sex) + std::to_string(i);
    scan::ScanOptions so;
    so.set_seed(s.person.seed + 77 + static_cast<std::uint64_t>(i));
    const scan::Scan scan = scan::scan_body(p.who.truth, mh.body_template(), scan::ScanTexture::checkerboard(), so);
    p.observed = scan.observed;
    scan::write_scan(scan, so, dir / p.id, "other generator", "checkerboard");
    const double height = bench::stature(p.who.truth);
    manifest += p.id + "," + std::string(1, p.who.sex) + ",40," + std::to_string(height) + ",70," + (dir / p.id / "scan.ply").string() + "," +
                (dir / p.id / "markers.csv").string() + "\n";
    out.push_back(std::move(p));
  }
  write_file_atomic(dir / "manifest.csv", manifest);
  return out;
}

void print_fits(const char* label, const store::Connection& db, const std::vector<Person>& people, const mesh::Triangles& tri,
                const std::string& extra) {
  store::CodecCache codecs(db);
  std::map<char, std::vector<mesh::Points>> fits;
  std::map<char, std::vector<bench::FitAgainstTruth>> groups;
  for (const Person& p : people) fits[p.who.sex].push_back(app::subject_body(db, codecs, p.id).positions);
  std::map<char, int> at;
  for (const Person& p : people) groups[p.who.sex].push_back({&fits[p.who.sex][static_cast<size_t>(at[p.who.sex]++)], &p.who.truth, &p.observed});
  for (const auto& [sex, group] : groups) {
    const bench::Split s = bench::split(group, tri);
    std::printf("%-10s %3c %7.2f %7.2f %7.2f %7.2f %7.2f %7.2f %+8.2f %7.2f  %s\n", label, sex, s.error, s.area, s.field, s.field_tangential,
                s.field_normal, s.own, s.stature_bias, s.unseen, extra.c_str());
  }
  std::fflush(stdout);
}
}  // namespace

int main(int argc, char** argv) {
  const Settings s = parse(argc, argv);
  try {
    body::MakeHuman mh(body::find_makehuman_data());
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("bench_coregistration-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    SteadyTime t0 = now();
    const std::vector<Person> people = scan_people(mh, s, dir);
    std::printf("people of the other generator (seed %llu), %d a sex, pose %.0f-%.0f degrees, bumps %.0f-%.0f mm; scanned in %.1f s\n",
                static_cast<unsigned long long>(s.person.seed), s.people, s.person.pose_min_deg, s.person.pose_max_deg, s.person.bump_min_mm,
                s.person.bump_max_mm, seconds_since(t0));
    store::Connection db = store::create_database(dir / "survey.bodydb");
    app::ImportOptions io;
    io.jobs = s.jobs;
    io.progress = false;
    io.makehuman_prior = s.makehuman_prior;
    io.makehuman = &mh;
    const app::ImportSummary imported = app::import_manifest(db, dir / "manifest.csv", app::makehuman_template_record(mh), io);
    if (imported.failed) {
      std::fprintf(stderr, "bench_coregistration: %d rows failed to import (first: %s)\n", imported.failed, imported.failures.front().reason.c_str());
      return 1;
    }
    const mesh::Triangles& tri = mh.body_template().mesh.triangles;
    std::printf("%-10s %3s %7s %7s %7s %7s %7s %7s %8s %7s\n", "fits", "sex", "error", "area", "field", "tang", "normal", "own", "stature", "unseen");
    char line[160];
    std::snprintf(line, sizeof line, "import %s: %.1f s", s.makehuman_prior ? "--prior makehuman" : "from the template", imported.seconds);
    print_fits("imported", db, people, tri, line);
    for (int r = 0; r < s.rounds; ++r) {
      app::CoregistrationOptions co;
      co.rounds = 1;
      co.components = s.components;
      co.jobs = s.jobs;
      co.until_mm = 0;
      co.progress = false;
      const app::CoregistrationSummary done = app::coregister(db, co);
      const app::RoundReport& rep = done.rounds.at(0);
      std::snprintf(line, sizeof line, "moved %.2f mm, area p99 %.2fx (%.2fx before), %.1f s = %.2fx the import", rep.movement_mean_mm,
                    rep.area_distortion, rep.area_distortion_before, rep.seconds, rep.seconds / imported.seconds);
      print_fits(("round " + std::to_string(rep.round)).c_str(), db, people, tri, line);
    }
    std::printf("(mm; error: mean over vertices, area: weighted by area; field: shared by the sex's bodies; own: each body's residual "
                "once the field and its own shift are out; unseen: the vertices the scan did not see; rounds of %d components)\n",
                s.components);
    std::filesystem::remove_all(dir);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_coregistration: %s\n", e.what());
    return 1;
  }
  return 0;
}
