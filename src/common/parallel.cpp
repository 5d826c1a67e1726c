#include "common/parallel.h"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace bodyspace {
namespace {
std::atomic<int> process_default{0};
}

int default_threads() {
  const int set = process_default.load();
  return set > 0 ? set : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

void set_default_threads(int threads) { process_default = std::max(0, threads); }

int parallel_workers(std::int64_t count, int threads, std::int64_t min_items_per_worker) {
  const std::int64_t wanted = threads > 0 ? threads : default_threads();
  const std::int64_t by_size = count / std::max<std::int64_t>(1, min_items_per_worker);
  return static_cast<int>(std::max<std::int64_t>(1, std::min({wanted, count, by_size})));
}

void parallel_for(std::int64_t count, int threads, const std::function<void(std::int64_t, int)>& body,
                  std::int64_t min_items_per_worker) {
  if (count <= 0) return;
  const int workers = parallel_workers(count, threads, min_items_per_worker);
  if (workers == 1) {
    for (std::int64_t i = 0; i < count; ++i) body(i, 0);
    return;
  }
  std::atomic<std::int64_t> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto work = [&](int worker) {
    for (std::int64_t i; (i = next.fetch_add(1)) < count;) {
      try {
        body(i, worker);
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        next = count;  // the others stop at their next item
      }
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(static_cast<size_t>(workers - 1));
  for (int w = 1; w < workers; ++w) pool.emplace_back(work, w);
  work(0);
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

void parallel_in_order(std::int64_t count, int threads, std::int64_t window,
                       const std::function<void(std::int64_t, int)>& produce, const std::function<void(std::int64_t)>& consume) {
  if (count <= 0) return;
  window = std::max<std::int64_t>(1, window);
  const int workers = parallel_workers(count, threads);
  if (workers == 1) {
    for (std::int64_t i = 0; i < count; ++i) {
      produce(i, 0);
      consume(i);
    }
    return;
  }
  std::mutex mutex;
  std::condition_variable changed;
  std::vector<char> ready(static_cast<size_t>(count), 0);
  std::int64_t next = 0, consumed = 0;
  bool stop = false;
  std::exception_ptr failure;
  auto fail = [&] {
    std::lock_guard<std::mutex> lock(mutex);
    if (!failure) failure = std::current_exception();
    stop = true;
    changed.notify_all();
  };
  auto work = [&](int worker) {
    for (;;) {
      std::int64_t i = 0;
      {
        std::unique_lock<std::mutex> lock(mutex);
        changed.wait(lock, [&] { return stop || next >= count || next < consumed + window; });
        if (stop || next >= count) return;
        i = next++;
      }
      try {
        produce(i, worker);
      } catch (...) {
        fail();
        return;
      }
      std::lock_guard<std::mutex> lock(mutex);
      ready[static_cast<size_t>(i)] = 1;
      changed.notify_all();
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(static_cast<size_t>(workers));
  for (int w = 0; w < workers; ++w) pool.emplace_back(work, w);
  for (std::int64_t c = 0; c < count; ++c) {
    {
      std::unique_lock<std::mutex> lock(mutex);
      changed.wait(lock, [&] { return stop || ready[static_cast<size_t>(c)] != 0; });
      if (stop) break;
    }
    try {
      consume(c);
    } catch (...) {
      fail();
      break;
    }
    std::lock_guard<std::mutex> lock(mutex);
    consumed = c + 1;
    changed.notify_all();
  }
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace bodyspace
