// OpenBLAS (Debian's BLAS under CHOLMOD and the PCA) starts its own threads and spins them
// while waiting. When the program already runs one job per core (import --jobs N), those
// threads oversubscribe the cores (measured: two fits side by side on 2 cores took 6.3 s
// with OpenBLAS's default threads, 4.8 s with one each). This caps them.
#pragma once

namespace bodyspace {

/// Sets OpenBLAS's thread count when OpenBLAS is the BLAS loaded (found at run time, so
/// any other BLAS works unchanged). Returns whether it was.
bool limit_blas_threads(int threads);

}  // namespace bodyspace
