#include "store/model_codec.h"

#include <cstring>

#include "common/byte_order.h"
#include "common/errors.h"

namespace bodyspace::store {
namespace {
constexpr char kModelMagic[4] = {'B', 'S', 'M', '1'};

template <class T>
T take(std::string_view bytes, std::size_t& at, const std::string& what) {
  if (at + sizeof(T) > bytes.size()) throw Error(ErrorKind::database, what + ": the stored model is truncated");
  return read_le<T>(bytes, at);
}
}  // namespace

std::string encode_model(const body::ShapeModel& m) {
  std::string out(kModelMagic, 4);
  out.reserve(4 + 12 + 8 * static_cast<std::size_t>(1 + m.mean.size() + m.variances.size()) +
              4 * static_cast<std::size_t>(m.components.size()));
  append_le(out, static_cast<std::uint32_t>(m.mean.size()));
  append_le(out, static_cast<std::uint32_t>(m.components.cols()));
  append_le(out, static_cast<std::uint32_t>(m.training_count));
  append_le(out, m.total_variance);
  for (Eigen::Index i = 0; i < m.mean.size(); ++i) append_le(out, m.mean(i));
  for (Eigen::Index i = 0; i < m.variances.size(); ++i) append_le(out, m.variances(i));
  for (Eigen::Index j = 0; j < m.components.cols(); ++j)
    for (Eigen::Index i = 0; i < m.components.rows(); ++i) append_le(out, static_cast<float>(m.components(i, j)));
  return out;
}

body::ShapeModel decode_model(std::string_view bytes, const std::string& what) {
  if (bytes.size() < 4 || std::memcmp(bytes.data(), kModelMagic, 4) != 0)
    throw Error(ErrorKind::database, what + ": not a bodyspace shape model");
  std::size_t at = 4;
  const auto d = take<std::uint32_t>(bytes, at, what), k = take<std::uint32_t>(bytes, at, what);
  body::ShapeModel m;
  m.training_count = static_cast<int>(take<std::uint32_t>(bytes, at, what));
  m.total_variance = take<double>(bytes, at, what);
  if (static_cast<std::uint64_t>(d) * k * 4 + (static_cast<std::uint64_t>(d) + k) * 8 + at != bytes.size())
    throw Error(ErrorKind::database, what + ": the stored model's size does not match its dimensions");
  m.mean.resize(d);
  for (std::uint32_t i = 0; i < d; ++i) m.mean(i) = read_le<double>(bytes, at);
  m.variances.resize(k);
  for (std::uint32_t i = 0; i < k; ++i) m.variances(i) = read_le<double>(bytes, at);
  m.components.resize(d, k);
  for (std::uint32_t j = 0; j < k; ++j)
    for (std::uint32_t i = 0; i < d; ++i) m.components(i, j) = read_le<float>(bytes, at);
  return m;
}

}  // namespace bodyspace::store
