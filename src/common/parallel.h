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

/// A pipeline whose results are taken in order: workers call produce(i, worker) for i in
/// [0, count), handed out in order, at most `window` items ahead of the calling thread, which
/// calls consume(i) for each i in turn as soon as it is produced (so with one worker each
/// item is consumed before the next is produced). produce(i) may write to slot i % window of
/// the caller's storage: consume(i) has returned before produce(i + window) starts. The first
/// exception, from either side, stops the rest and is rethrown here once every worker stopped.
void parallel_in_order(std::int64_t count, int threads, std::int64_t window,
                       const std::function<void(std::int64_t i, int worker)>& produce, const std::function<void(std::int64_t i)>& consume);

}  // namespace bodyspace
