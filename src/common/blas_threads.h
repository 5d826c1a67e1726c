// OpenBLAS (Debian's BLAS under CHOLMOD and the PCA) starts its own threads and spins them
// while waiting. When the program already runs one job per core (import --jobs N), those
// threads oversubscribe the cores (measured: two fits side by side on 2 cores took 6.3 s
// with OpenBLAS's default threads, 4.8 s with one each). This caps them.
#pragma once

namespace bodyspace {

/// Sets OpenBLAS's thread count when OpenBLAS is the BLAS loaded (found at run time, so
/// any other BLAS works unchanged). Returns whether it was.
bool limit_blas_threads(int threads);

/// Caps OpenBLAS's threads for a scope and restores the count it found. The registration
/// uses it: its factorisations gain little from a second thread, and OpenBLAS's spinning
/// threads steal the cores its closest-point threads run on (measured on 2 cores: a fit
/// 4.2 -> 3.1 s, the closest points alone 0.6 -> 0.3 s).
class ScopedBlasThreads {
 public:
  explicit ScopedBlasThreads(int threads);
  ~ScopedBlasThreads();
  ScopedBlasThreads(const ScopedBlasThreads&) = delete;
  ScopedBlasThreads& operator=(const ScopedBlasThreads&) = delete;

 private:
  int previous_ = 0;  // 0: OpenBLAS is not the BLAS loaded
};

}  // namespace bodyspace
