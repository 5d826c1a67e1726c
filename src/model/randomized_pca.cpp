#include "model/randomized_pca.h"

#include <cmath>
#include <future>
#include <string>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>

#include "common/blas_threads.h"
#include "common/errors.h"
#include "model/blas.h"
#include "common/progress.h"
#include "common/random.h"


namespace bodyspace::model {
namespace {

// A block's bytes: large enough that each GEMM runs near BLAS's peak, small enough that the
// block is a small share of what the method holds (64 MB: 200 bodies of 13,380 vertices).
constexpr std::size_t kBlockBytes = std::size_t{64} << 20;

// An orthonormal basis of W's columns (thin Householder QR; W has full column rank in practice,
// and a rank-deficient W still gives orthonormal columns spanning it).
Eigen::MatrixXd orthonormal(const Eigen::MatrixXd& w) {
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(w);
  return qr.householderQ() * Eigen::MatrixXd::Identity(w.rows(), w.cols());
}

// For one block X' (b x d, row-major, shifted): Z = X' Q (b x l) and W += X'^T Z. A row-major
// b x d block is, in memory, the column-major d x b matrix A = X'^T that BLAS takes.
void accumulate(const body::BodyMatrix& x, const Eigen::MatrixXd& q, Eigen::MatrixXd& z, Eigen::MatrixXd& w) {
  const int b = static_cast<int>(x.rows()), d = static_cast<int>(x.cols()), l = static_cast<int>(q.cols());
  z.resize(b, l);
  const double one = 1, zero = 0;
  dgemm_("T", "N", &b, &l, &d, &one, x.data(), &d, q.data(), &d, &zero, z.data(), &b);
  dgemm_("N", "N", &d, &l, &b, &one, x.data(), &d, z.data(), &b, &one, w.data(), &d);
}

void check_randomized_request(Eigen::Index m, Eigen::Index d, const PcaOptions& o) {
  if (m < 2) throw_usage("a shape model needs at least 2 bodies, got " + std::to_string(m));
  if (d % 3 != 0 || d == 0) throw_usage("bodies must be 3n coordinates");
  const int k = o.components;
  if (k < 1 || k > m - 1)
    throw_usage(std::to_string(k) + " components asked of " + std::to_string(m) + " bodies: the randomized PCA needs 1 to " +
                std::to_string(m - 1));
  if (o.oversampling < 0) throw_usage("the oversampling must be 0 or more");
  if (o.power_iterations < 0) throw_usage("the power iterations must be 0 or more");
}

// The starting subspace: an orthonormal basis of a d x l Gaussian matrix drawn from `seed`.
Eigen::MatrixXd random_start_basis(Eigen::Index d, Eigen::Index l, std::uint64_t seed) {
  Eigen::MatrixXd q(d, l);
  Random random(seed);
  for (Eigen::Index c = 0; c < l; ++c)
    for (Eigen::Index r = 0; r < d; ++r) q(r, c) = random.normal();
  return orthonormal(q);
}

// The bodies block by block, in order. The next block is read (decoded, on every core) while
// this one is multiplied: decoding is most of a pass, and BLAS on one thread leaves the cores
// to it (measured on 2 cores, 9000 stored bodies, k = 50: 33.7 s with the two in turn and
// OpenBLAS's threads spinning between its calls, 25.6 s overlapped).
class BlockReader {
 public:
  BlockReader(const BodySource& bodies, Eigen::Index block_rows)
      : bodies_(bodies), block_rows_(block_rows), m_(bodies.count()), d_(bodies.dimension()) {}

  // visit(first, block) for each block; `block` may be changed in place.
  template <class Visit>
  void for_each_block(Visit&& visit) {
    start_reading(0);
    for (Eigen::Index first = 0; first < m_; first += block_rows_) {
      const Eigen::Index rows = std::min(block_rows_, m_ - first);
      reading_.get();
      std::swap(block_, next_);
      start_reading(first + block_rows_);
      if (block_.rows() != rows || block_.cols() != d_) throw_internal("randomized_model: a source read the wrong shape");
      visit(first, block_);
    }
  }

 private:
  void start_reading(Eigen::Index first) {
    if (first < m_)
      reading_ = std::async(std::launch::async, [this, first] { bodies_.read(first, std::min(block_rows_, m_ - first), next_); });
  }

  const BodySource& bodies_;
  Eigen::Index block_rows_, m_, d_;
  body::BodyMatrix block_, next_;
  std::future<void> reading_;  // last, so that it is waited for before the blocks go
};

// What the first pass gathers besides W: the shift every pass subtracts (the first block's
// mean, which keeps the sums well conditioned), and the shifted bodies' sum and squared norms.
struct FirstPassSums {
  Eigen::RowVectorXd shift;
  Eigen::VectorXd sum;  // of the shifted bodies
  double squares = 0;   // their squared norms
};

// Shifts a block in place; on the first pass also checks its bodies are finite, takes the
// shift from the first block, and adds to the sums.
void shift_block(Eigen::Index first, Eigen::Index m, bool first_pass, body::BodyMatrix& block, FirstPassSums& sums) {
  if (first_pass) {
    for (Eigen::Index r = 0; r < block.rows(); ++r)
      if (!block.row(r).allFinite())
        throw_usage("body " + std::to_string(first + r + 1) + " of " + std::to_string(m) + " has a coordinate that is not a finite number");
    if (first == 0) sums.shift = block.colwise().mean();
  }
  block.rowwise() -= sums.shift;
  if (first_pass) {
    sums.sum += block.colwise().sum().transpose();
    sums.squares += block.squaredNorm();
  }
}

// Rayleigh-Ritz in span(Q): H = Q^T C Q (W = C Q, centred); its top k eigenpairs give the
// components and variances, and, when y (the last pass's X' Q) is given, the training weights.
void rayleigh_ritz(const Eigen::MatrixXd& q, const Eigen::MatrixXd& w, int k, Eigen::Index m, const Eigen::RowVectorXd& delta_q,
                   Eigen::MatrixXd* y, body::ShapeModel& model, Eigen::MatrixXd* training_weights) {
  Eigen::MatrixXd h = q.transpose() * w;
  h = (0.5 * (h + h.transpose())).eval();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(h);
  const Eigen::VectorXd lambda = es.eigenvalues().reverse().head(k);
  const Eigen::MatrixXd v = es.eigenvectors().rowwise().reverse().leftCols(k);
  const double floor = 1e-18 * std::max(1.0, model.total_variance * static_cast<double>(m - 1));
  for (int i = 0; i < k; ++i)
    if (!(lambda(i) > floor))
      throw_usage("the bodies span only " + std::to_string(i) + " directions: " + std::to_string(k) + " components are too many");
  model.components = q * v;
  model.variances = lambda / static_cast<double>(m - 1);
  if (y) {
    y->rowwise() -= delta_q;
    *training_weights = *y * v;
  }
}

}  // namespace

body::ShapeModel randomized_model(const BodySource& bodies, const PcaOptions& o, Eigen::MatrixXd* training_weights) {
  const Eigen::Index m = bodies.count(), d = bodies.dimension();
  check_randomized_request(m, d, o);
  const int k = o.components;
  const Eigen::Index l = std::min<Eigen::Index>({k + o.oversampling, m, d});
  Eigen::MatrixXd q = random_start_basis(d, l, o.seed);

  const Eigen::Index block_rows = block_rows_for(bodies, kBlockBytes);
  const Eigen::Index blocks = (m + block_rows - 1) / block_rows;
  const int passes = o.power_iterations + 1;
  Progress progress("PCA (randomized, " + std::to_string(passes) + " passes)", static_cast<long>(passes * blocks), o.progress);

  FirstPassSums sums;
  sums.sum = Eigen::VectorXd::Zero(d);
  Eigen::VectorXd delta;          // mean - shift
  Eigen::MatrixXd w(d, l), z, y;  // y: the last pass's X' Q, for the weights
  const bool want_weights = training_weights != nullptr;
  body::ShapeModel model;
  model.training_count = static_cast<int>(m);
  const ScopedBlasThreads one_blas_thread(1);
  BlockReader reader(bodies, block_rows);
  for (int pass = 0; pass < passes; ++pass) {
    const bool first_pass = pass == 0, last_pass = pass == passes - 1;
    if (last_pass && want_weights) y.resize(m, l);
    w.setZero();
    reader.for_each_block([&](Eigen::Index first, body::BodyMatrix& block) {
      shift_block(first, m, first_pass, block, sums);
      accumulate(block, q, z, w);
      if (last_pass && want_weights) y.middleRows(first, block.rows()) = z;
      progress.tick();
    });
    if (first_pass) {
      delta = sums.sum / static_cast<double>(m);
      model.mean = sums.shift.transpose() + delta;
      model.total_variance = (sums.squares - static_cast<double>(m) * delta.squaredNorm()) / static_cast<double>(m - 1);
    }
    // The centring: Xc^T Xc Q = X'^T X' Q - m delta (delta^T Q).
    const Eigen::RowVectorXd delta_q = delta.transpose() * q;
    w.noalias() -= static_cast<double>(m) * delta * delta_q;
    if (!last_pass) {
      q = orthonormal(w);
      continue;
    }
    rayleigh_ritz(q, w, k, m, delta_q, want_weights ? &y : nullptr, model, training_weights);
  }
  progress.finish();
  return model;
}

}  // namespace bodyspace::model
