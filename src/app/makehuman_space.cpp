#include "app/makehuman_space.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>

#include "body/population.h"
#include "common/errors.h"
#include "common/file_util.h"
#include "common/hash.h"
#include "common/parallel.h"
#include "model/shape_model.h"

namespace bodyspace::app {
namespace {

// The entry (native byte order: the cache is this machine's): the magic, the coordinate and
// component counts, the training count and total variance, the mean, the components (column
// by column), the variances, and last the FNV-1a hash of all that.
constexpr std::string_view kSpaceMagic = "bodyspace makehuman space 1\n";
constexpr size_t kHashBytes = 16;  // fnv1a64_hex

body::PopulationOptions population_of(char sex) {
  body::PopulationOptions po;
  po.seed = 1;
  po.sex = sex == 'F' ? body::SexChoice::female : body::SexChoice::male;
  return po;
}

template <class T>
void put(std::string& out, const T& value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof value);
}
void put_doubles(std::string& out, const double* p, Eigen::Index n) {
  out.append(reinterpret_cast<const char*>(p), static_cast<size_t>(n) * sizeof(double));
}

std::string encode_space(const body::ShapeModel& m) {
  std::string out(kSpaceMagic);
  put(out, static_cast<std::int64_t>(m.mean.size()));
  put(out, static_cast<std::int64_t>(m.components.cols()));
  put(out, static_cast<std::int64_t>(m.training_count));
  put(out, m.total_variance);
  put_doubles(out, m.mean.data(), m.mean.size());
  put_doubles(out, m.components.data(), m.components.size());  // column-major: column by column
  put_doubles(out, m.variances.data(), m.variances.size());
  return out + fnv1a64_hex(out);
}

std::optional<body::ShapeModel> decode_space(std::string_view whole, Eigen::Index coordinates, int components) {
  if (whole.size() < kHashBytes) return std::nullopt;
  const std::string_view bytes = whole.substr(0, whole.size() - kHashBytes);
  if (fnv1a64_hex(bytes) != whole.substr(bytes.size()) || bytes.substr(0, kSpaceMagic.size()) != kSpaceMagic) return std::nullopt;
  size_t at = kSpaceMagic.size();
  auto get = [&](auto& value) {
    if (bytes.size() - at < sizeof value) return false;
    std::memcpy(&value, bytes.data() + at, sizeof value);
    at += sizeof value;
    return true;
  };
  std::int64_t n = 0, k = 0, count = 0;
  body::ShapeModel m;
  if (!get(n) || !get(k) || !get(count) || !get(m.total_variance) || n != coordinates || k != components || count < 2) return std::nullopt;
  const size_t doubles = static_cast<size_t>(n) + static_cast<size_t>(n * k) + static_cast<size_t>(k);
  if (bytes.size() - at != doubles * sizeof(double)) return std::nullopt;
  m.training_count = static_cast<int>(count);
  m.mean.resize(n);
  m.components.resize(n, k);
  m.variances.resize(k);
  auto get_doubles = [&](double* p, Eigen::Index size) {
    std::memcpy(p, bytes.data() + at, static_cast<size_t>(size) * sizeof(double));
    at += static_cast<size_t>(size) * sizeof(double);
  };
  get_doubles(m.mean.data(), n);
  get_doubles(m.components.data(), n * k);
  get_doubles(m.variances.data(), k);
  if (!m.mean.allFinite() || !m.components.allFinite() || !m.variances.allFinite() || !(m.variances.minCoeff() >= 0)) return std::nullopt;
  return m;
}

body::ShapeModel build_space(body::MakeHuman& model, char sex, const MakeHumanSpaceOptions& o) {
  const body::PopulationOptions po = population_of(sex);
  body::BodyMatrix X(o.bodies, 3 * static_cast<Eigen::Index>(model.body_template().vertex_count()));
  parallel_for(o.bodies, 0, [&](std::int64_t i, int) {
    body::Person p = body::draw_person(po, static_cast<int>(i));
    X.row(i) = body::as_row(body::realise_person(model, p));
  });
  model::PcaOptions pca;
  pca.components = o.components;
  return model::build_model_in_place(X, pca);
}

}  // namespace

body::ShapeModel makehuman_space(body::MakeHuman& model, char sex, const MakeHumanSpaceOptions& o, const std::filesystem::path& cache) {
  if (sex != 'F' && sex != 'M') throw_usage(std::string("MakeHuman's shape space is of sex F or M, not '") + sex + "'");
  if (o.bodies < 2 || o.components < 1 || o.components >= o.bodies)
    throw_usage("MakeHuman's shape space needs at least 2 bodies and 1 to bodies - 1 components (got " + std::to_string(o.bodies) +
                " and " + std::to_string(o.components) + ")");
  if (cache.empty()) return build_space(model, sex, o);
  // The key: the template, the sex, the settings, and the population's first body (which
  // other MakeHuman data would change).
  body::Person first = body::draw_person(population_of(sex), 0);
  const mesh::Points first_body = body::realise_person(model, first);
  const mesh::Points& t = model.body_template().mesh.positions;
  std::string key(kSpaceMagic);
  key += std::string(1, sex) + " " + std::to_string(o.bodies) + " " + std::to_string(o.components) + "\n";
  key.append(reinterpret_cast<const char*>(t.data()), static_cast<size_t>(t.size()) * sizeof(double));
  key.append(reinterpret_cast<const char*>(first_body.data()), static_cast<size_t>(first_body.size()) * sizeof(double));
  const std::filesystem::path entry = cache / ("makehuman-space-" + fnv1a64_hex(key) + ".bin");
  const Eigen::Index coordinates = 3 * t.rows();
  const auto largest = kSpaceMagic.size() + 32 + 8 * static_cast<std::uintmax_t>(coordinates * (o.components + 1) + o.components) + kHashBytes;
  std::error_code ec;
  if (std::filesystem::is_regular_file(entry, ec) && std::filesystem::file_size(entry, ec) <= largest && !ec) {
    try {
      if (std::optional<body::ShapeModel> kept = decode_space(read_file(entry), coordinates, o.components)) return std::move(*kept);
    } catch (const Error&) {
      // unreadable: made again below
    }
  }
  body::ShapeModel made = build_space(model, sex, o);
  try {
    std::filesystem::create_directories(cache, ec);
    write_file_atomic(entry, encode_space(made));
  } catch (const Error&) {
    // a folder that cannot be written: the next run builds it again
  }
  return made;
}

}  // namespace bodyspace::app
