// Bodies read in blocks, as many times as a method needs: what lets a PCA of 100,000 people
// hold one block of bodies at a time instead of the m x 3n matrix (32 GB at that size).
// A source may decode its bodies from a database on each read (app/member_bodies.h) or hold
// them in memory (MatrixBodies).
#pragma once
#include <functional>

#include "model/shape_model.h"

namespace bodyspace::model {

class BodySource {
 public:
  virtual ~BodySource() = default;
  virtual Eigen::Index count() const = 0;      ///< m
  virtual Eigen::Index dimension() const = 0;  ///< 3n
  /// Rows [first, first + rows) into `out`, resized to rows x dimension() (a caller that reuses
  /// `out` for blocks of one size allocates once). Reading the same rows twice gives the same
  /// values. \throw what the source meets (a body that does not decode names itself).
  virtual void read(Eigen::Index first, Eigen::Index rows, body::BodyMatrix& out) const = 0;
};

/// A source over a matrix in memory (rows are bodies); the matrix must outlive it.
class MatrixBodies : public BodySource {
 public:
  explicit MatrixBodies(const body::BodyMatrix& bodies) : bodies_(bodies) {}
  Eigen::Index count() const override { return bodies_.rows(); }
  Eigen::Index dimension() const override { return bodies_.cols(); }
  void read(Eigen::Index first, Eigen::Index rows, body::BodyMatrix& out) const override;

 private:
  const body::BodyMatrix& bodies_;
};

/// Calls visit(first, block) for consecutive blocks of at most block_rows rows, in order, each
/// row once; `block` is reused from one call to the next.
void for_each_block(const BodySource& source, Eigen::Index block_rows,
                    const std::function<void(Eigen::Index first, const body::BodyMatrix& block)>& visit);

/// Every row in one matrix (what the exact Gram method needs).
body::BodyMatrix read_all(const BodySource& source);

/// The m x m Gram matrix of the centred bodies, (x_i - mean) . (x_j - mean), from blocks of
/// `block_rows` bodies: only it and two blocks are held, never m x 3n. Each block is read
/// about m / (2 block_rows) + 1 times. What the evaluation needs, for a model of any size.
Eigen::MatrixXd centred_gram(const BodySource& source, Eigen::Index block_rows = 256);

/// The rows a block of bodies should have so that it takes about `bytes` (at least 1 row).
Eigen::Index block_rows_for(const BodySource& source, std::size_t bytes);

}  // namespace bodyspace::model
