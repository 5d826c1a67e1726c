#include "helpers.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdlib>
#include <cstdio>
#include <fstream>
#include <map>
#include <random>
#include <stdexcept>
#include <sys/wait.h>

#include "body/data_dir.h"
#include "body/population.h"
#include "mesh/mesh_file.h"
#include "store/database.h"

namespace bodyspace::test {

mesh::Mesh unit_cube() {
  mesh::Mesh m;
  m.positions.resize(8, 3);
  for (int i = 0; i < 8; ++i) m.positions.row(i) << (i & 1), (i >> 1) & 1, (i >> 2) & 1;
  m.triangles.resize(12, 3);
  // Two triangles a face, counter-clockwise seen from outside.
  m.triangles << 0, 2, 1, 1, 2, 3,   // z = 0
      4, 5, 6, 5, 7, 6,              // z = 1
      0, 1, 4, 1, 5, 4,              // y = 0
      2, 6, 3, 3, 6, 7,              // y = 1
      0, 4, 2, 2, 4, 6,              // x = 0
      1, 3, 5, 3, 7, 5;              // x = 1
  return m;
}

mesh::Mesh icosphere(int levels, double radius) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                                    {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<int, 3>> f = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                                       {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                                       {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  for (auto& p : v) p.normalize();
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      const auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back((v[static_cast<size_t>(a)] + v[static_cast<size_t>(b)]).normalized());
      return mid[key] = static_cast<int>(v.size()) - 1;
    };
    std::vector<std::array<int, 3>> g;
    for (const auto& tri : f) {
      const int a = midpoint(tri[0], tri[1]), b = midpoint(tri[1], tri[2]), c = midpoint(tri[2], tri[0]);
      g.push_back({tri[0], a, c});
      g.push_back({tri[1], b, a});
      g.push_back({tri[2], c, b});
      g.push_back({a, b, c});
    }
    f.swap(g);
  }
  mesh::Mesh m;
  m.positions.resize(static_cast<Eigen::Index>(v.size()), 3);
  for (size_t i = 0; i < v.size(); ++i) m.positions.row(static_cast<Eigen::Index>(i)) = radius * v[i].transpose();
  m.triangles.resize(static_cast<Eigen::Index>(f.size()), 3);
  for (size_t i = 0; i < f.size(); ++i) m.triangles.row(static_cast<Eigen::Index>(i)) << f[i][0], f[i][1], f[i][2];
  return m;
}

namespace {
// An exclusive lock on a file, held for the object's life.
class FixtureLock {
 public:
  explicit FixtureLock(const std::filesystem::path& path) : fd_(::open(path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644)) {
    if (fd_ < 0 || ::flock(fd_, LOCK_EX) != 0) throw std::runtime_error("fixture: cannot lock " + path.string());
  }
  ~FixtureLock() { ::close(fd_); }
  FixtureLock(const FixtureLock&) = delete;
  FixtureLock& operator=(const FixtureLock&) = delete;

 private:
  int fd_;
};
}  // namespace

std::filesystem::path cached_fixture(const std::string& name, const std::function<void(const std::filesystem::path&)>& make) {
  namespace fs = std::filesystem;
  // Named by the CLI's size and time, so that a rebuilt CLI makes it again.
  const fs::path cli = BODYSPACE_CLI_PATH;
  const auto stamp = fs::last_write_time(cli).time_since_epoch().count();
  const fs::path root = fs::path(BODYSPACE_BINARY_DIR) / "test-fixtures";
  const fs::path dir = root / (name + "-" + std::to_string(fs::file_size(cli)) + "-" + std::to_string(stamp));
  fs::create_directories(root);
  const FixtureLock lock(dir.string() + ".lock");
  if (!fs::exists(dir / "complete")) {
    fs::remove_all(dir);
    fs::create_directories(dir);
    make(dir);
    write_text(dir / "complete", "");
    // The same fixture made by earlier builds' CLIs is stale: removed, so that the build
    // folder does not grow by a fixture a rebuild.
    std::error_code ec;
    const std::string prefix = name + "-", own = dir.filename().string();
    for (const auto& entry : fs::directory_iterator(root, ec)) {
      const std::string file = entry.path().filename().string();
      const bool same_name = file.rfind(prefix, 0) == 0 && file.size() > prefix.size() && std::isdigit(static_cast<unsigned char>(file[prefix.size()]));
      if (same_name && file != own && file != own + ".lock") fs::remove_all(entry.path(), ec);
    }
  }
  return dir;
}

TempDir::TempDir() {
  static std::mt19937_64 rng{std::random_device{}()};
  path_ = std::filesystem::temp_directory_path() / ("bodyspace-test-" + std::to_string(rng()));
  std::filesystem::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

void write_text(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

body::MakeHuman& makehuman() {
  static body::MakeHuman model(body::find_makehuman_data());
  return model;
}

mesh::Points write_drawn_body(const std::filesystem::path& dir, const std::string& name, std::uint64_t seed) {
  body::PopulationOptions po;
  po.seed = seed;
  body::Person p = body::draw_person(po, 0);
  mesh::Mesh m;
  m.positions = body::realise_person(makehuman(), p);
  m.triangles = makehuman().body_template().mesh.triangles;
  std::filesystem::create_directories(dir / "bodies");
  mesh::write_mesh(m, dir / "bodies" / (name + ".ply"));
  return m.positions;
}

ScannedPerson bench_scanned_person(std::uint64_t person_seed, bool male, std::uint64_t scan_seed) {
  body::PopulationOptions po;
  po.seed = person_seed;
  po.sex = male ? body::SexChoice::male : body::SexChoice::female;
  po.pose_deg = 5;
  body::Person person = body::draw_person(po, 0);
  ScannedPerson out;
  out.truth = body::realise_person(makehuman(), person);
  scan::ScanOptions so;
  so.set_seed(scan_seed);
  so.heads.noise_m = 0.001;
  so.markers.placement_noise_m = 0.005;
  out.scan = scan::scan_body(out.truth, makehuman().body_template(), scan::ScanTexture::checkerboard(), so);
  return out;
}

CliResult run_cli(const std::string& args) {
  const std::string cmd = std::string(BODYSPACE_CLI_PATH) + " " + args + " 2>&1";
  CliResult r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.output.append(buf.data(), n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string scalar_text(const std::string& db, const std::string& sql) {
  const store::Connection c = store::open_database(db, false);
  store::Statement st = c.prepare(sql);
  if (!st.step()) throw Error(ErrorKind::internal, "scalar_text: no row from " + sql);
  return st.is_null(0) ? "NULL" : st.text(0);
}

SphereTemplate::SphereTemplate() {
  for (int i = 0; i < 12; ++i) landmarks.push_back({"l" + std::to_string(i), i, ""});  // the icosahedron's corners
}

std::vector<scan::Marker> SphereTemplate::markers_on(const mesh::Points& body) const {
  std::vector<scan::Marker> m;
  for (const auto& l : landmarks) m.push_back({l.name, body.row(l.vertex).transpose()});
  return m;
}

namespace {
bool near(const Rgb& a, const Rgb& b, int tolerance) {
  return std::abs(a.r - b.r) <= tolerance && std::abs(a.g - b.g) <= tolerance && std::abs(a.b - b.b) <= tolerance;
}
template <typename Keep>
PixelBox box_of(const Image& image, Keep keep) {
  PixelBox out;
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x)
      if (keep(image.at(x, y))) {
        ++out.count;
        out.x0 = std::min(out.x0, x), out.y0 = std::min(out.y0, y), out.x1 = std::max(out.x1, x), out.y1 = std::max(out.y1, y);
      }
  return out;
}
}  // namespace

PixelBox pixels_near(const Image& image, Rgb colour, int tolerance) {
  return box_of(image, [&](const Rgb& p) { return near(p, colour, tolerance); });
}
PixelBox pixels_not(const Image& image, Rgb background, int tolerance) {
  return box_of(image, [&](const Rgb& p) { return !near(p, background, tolerance); });
}

}  // namespace bodyspace::test
