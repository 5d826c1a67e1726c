#include "model/body_source.h"

#include "common/errors.h"
#include "model/blas.h"

namespace bodyspace::model {

void MatrixBodies::read(Eigen::Index first, Eigen::Index rows, body::BodyMatrix& out) const {
  if (first < 0 || rows < 0 || first + rows > bodies_.rows()) throw_internal("MatrixBodies::read: rows out of range");
  out = bodies_.middleRows(first, rows);
}

void for_each_block(const BodySource& source, Eigen::Index block_rows,
                    const std::function<void(Eigen::Index first, const body::BodyMatrix& block)>& visit) {
  if (block_rows < 1) throw_internal("for_each_block: a block needs a row");
  body::BodyMatrix block;
  const Eigen::Index m = source.count();
  for (Eigen::Index first = 0; first < m; first += block_rows) {
    source.read(first, std::min(block_rows, m - first), block);
    visit(first, block);
  }
}

body::BodyMatrix read_all(const BodySource& source) {
  body::BodyMatrix all;
  source.read(0, source.count(), all);
  return all;
}

Eigen::MatrixXd centred_gram(const BodySource& source, Eigen::Index block_rows) {
  const Eigen::Index m = source.count(), d = source.dimension();
  if (m < 1 || d < 1) throw_usage("a Gram matrix needs at least one body");
  block_rows = std::max<Eigen::Index>(1, block_rows);
  // Every body less the first: the products are then of displacements of centimetres, not
  // of positions of metres, which would cancel most of their digits when centred.
  body::BodyMatrix first;
  source.read(0, 1, first);
  const Eigen::RowVectorXd shift = first.row(0);
  Eigen::MatrixXd g(m, m), part;
  body::BodyMatrix a, b;
  const int ld = static_cast<int>(d);
  const double one = 1, zero = 0;
  for (Eigen::Index i = 0; i < m; i += block_rows) {
    const Eigen::Index ri = std::min(block_rows, m - i);
    source.read(i, ri, a);
    a.rowwise() -= shift;
    // A row-major block of bodies is, to BLAS, the column-major d x rows matrix A: A^T A.
    const int ni = static_cast<int>(ri);
    part.resize(ri, ri);
    dsyrk_("L", "T", &ni, &ld, &one, a.data(), &ld, &zero, part.data(), &ni);
    part.triangularView<Eigen::StrictlyUpper>() = part.transpose();
    g.block(i, i, ri, ri) = part;
    for (Eigen::Index j = i + ri; j < m; j += block_rows) {
      const Eigen::Index rj = std::min(block_rows, m - j);
      source.read(j, rj, b);
      b.rowwise() -= shift;
      const int nj = static_cast<int>(rj);
      part.resize(ri, rj);
      dgemm_("T", "N", &ni, &nj, &ld, &one, a.data(), &ld, b.data(), &ld, &zero, part.data(), &ni);
      g.block(i, j, ri, rj) = part;
      g.block(j, i, rj, ri) = part.transpose();
    }
  }
  // Centred: C G C with C = I - 11^T / m (a shift of every body cancels here).
  const Eigen::VectorXd row_mean = g.rowwise().mean();
  const double all_mean = row_mean.mean();
  g.colwise() -= row_mean;
  g.rowwise() -= row_mean.transpose();
  g.array() += all_mean;
  return g;
}

Eigen::Index block_rows_for(const BodySource& source, std::size_t bytes) {
  const auto row_bytes = static_cast<std::size_t>(std::max<Eigen::Index>(1, source.dimension())) * sizeof(double);
  return std::max<Eigen::Index>(1, static_cast<Eigen::Index>(bytes / row_bytes));
}

}  // namespace bodyspace::model
