#include "model/body_source.h"

#include "common/errors.h"

namespace bodyspace::model {

void MatrixBodies::read(Eigen::Index first, Eigen::Index rows, BodyMatrix& out) const {
  if (first < 0 || rows < 0 || first + rows > bodies_.rows()) throw_internal("MatrixBodies::read: rows out of range");
  out = bodies_.middleRows(first, rows);
}

void for_each_block(const BodySource& source, Eigen::Index block_rows,
                    const std::function<void(Eigen::Index first, const BodyMatrix& block)>& visit) {
  if (block_rows < 1) throw_internal("for_each_block: a block needs a row");
  BodyMatrix block;
  const Eigen::Index m = source.count();
  for (Eigen::Index first = 0; first < m; first += block_rows) {
    source.read(first, std::min(block_rows, m - first), block);
    visit(first, block);
  }
}

BodyMatrix read_all(const BodySource& source) {
  BodyMatrix all;
  source.read(0, source.count(), all);
  return all;
}

Eigen::Index block_rows_for(const BodySource& source, std::size_t bytes) {
  const auto row_bytes = static_cast<std::size_t>(std::max<Eigen::Index>(1, source.dimension())) * sizeof(double);
  return std::max<Eigen::Index>(1, static_cast<Eigen::Index>(bytes / row_bytes));
}

}  // namespace bodyspace::model
