// The one way the library spreads work over cores: parallel_for over an index range, with the
// thread count every caller honours (an option, or the process default the CLI's --threads
// sets), the first failure stopping the rest and rethrown on the caller's thread.
#pragma once
#include <cstdint>
#include <functional>

namespace bodyspace {

/// The thread count that `threads = 0` means: set_default_threads' value, or one a core.
int default_threads();
/// Sets what `threads = 0` means for the whole process (the CLI's --threads); 0: one a core.
void set_default_threads(int threads);

/// How many workers parallel_for uses for `count` items: min(threads or the default, count,
/// count / min_items_per_worker), at least 1.
int parallel_workers(std::int64_t count, int threads = 0, std::int64_t min_items_per_worker = 1);

/// Calls body(i, worker) for every i in [0, count), items handed out in order to whichever of
/// parallel_workers(...) workers is free (the calling thread is worker 0); `worker` indexes
/// per-worker scratch. The first exception stops the items not yet started and is rethrown
/// here once every worker has stopped.
void parallel_for(std::int64_t count, int threads, const std::function<void(std::int64_t i, int worker)>& body,
                  std::int64_t min_items_per_worker = 1);

}  // namespace bodyspace
