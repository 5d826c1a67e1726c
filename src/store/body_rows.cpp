#include "store/body_rows.h"

#include <cstring>

#include "common/errors.h"
#include "common/parallel.h"

namespace bodyspace::store {

void decode_bodies(const BodyCodec& codec, const std::vector<BodyBytes>& rows, body::BodyMatrix& out,
                   const std::function<std::string(std::size_t)>& what) {
  const int n = codec.vertex_count();
  const auto count = static_cast<std::int64_t>(rows.size());
  out.resize(static_cast<Eigen::Index>(count), 3 * n);
  // A decode takes ~0.5 ms: fewer than 50 rows a worker do not pay for a thread.
  constexpr std::int64_t kRowsPerWorker = 50;
  std::vector<mesh::Points> scratch(static_cast<size_t>(parallel_workers(count, 0, kRowsPerWorker)));
  parallel_for(
      count, 0,
      [&](std::int64_t i, int worker) {
        const BodyBytes& b = rows[static_cast<size_t>(i)];
        auto row = out.row(static_cast<Eigen::Index>(i));
        if (b.raw_positions) {
          if (b.bytes.size() != 24 * static_cast<std::size_t>(n))
            throw_usage(what(static_cast<size_t>(i)) + " has the wrong number of vertices");
          std::memcpy(row.data(), b.bytes.data(), b.bytes.size());
          return;
        }
        mesh::Points& p = scratch[static_cast<size_t>(worker)];
        codec.decode(b.bytes, p, what(static_cast<size_t>(i)));
        row = Eigen::Map<const Eigen::RowVectorXd>(p.data(), 3 * n);
      },
      kRowsPerWorker);
}

}  // namespace bodyspace::store
