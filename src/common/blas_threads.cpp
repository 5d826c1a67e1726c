#include "common/blas_threads.h"

#include <dlfcn.h>

namespace bodyspace {

bool limit_blas_threads(int threads) {
  using SetThreads = void (*)(int);
  // The symbol exists only in OpenBLAS; the reference BLAS has no threads to cap.
  const auto set = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
  if (!set) return false;
  set(threads < 1 ? 1 : threads);
  return true;
}

ScopedBlasThreads::ScopedBlasThreads(int threads) {
  using GetThreads = int (*)();
  const auto get = reinterpret_cast<GetThreads>(dlsym(RTLD_DEFAULT, "openblas_get_num_threads"));
  if (!get) return;
  previous_ = get();
  limit_blas_threads(threads);
}

ScopedBlasThreads::~ScopedBlasThreads() {
  if (previous_ > 0) limit_blas_threads(previous_);
}

}  // namespace bodyspace
