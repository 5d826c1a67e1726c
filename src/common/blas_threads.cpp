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

}  // namespace bodyspace
