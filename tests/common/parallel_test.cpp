#include <catch2/catch.hpp>

#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

#include "common/parallel.h"

using namespace bodyspace;

TEST_CASE("parallel_for visits every index once, on at most the workers it says", "[common][parallel]") {
  const std::int64_t count = 10007;
  std::vector<std::atomic<int>> seen(static_cast<size_t>(count));
  const int workers = parallel_workers(count, 3);
  CHECK(workers == 3);
  std::atomic<int> worst_worker{0};
  parallel_for(count, 3, [&](std::int64_t i, int worker) {
    ++seen[static_cast<size_t>(i)];
    int w = worst_worker.load();
    while (worker > w && !worst_worker.compare_exchange_weak(w, worker)) {
    }
  });
  for (const auto& s : seen) REQUIRE(s == 1);
  CHECK(worst_worker < workers);
  // Never more workers than items, nor than the items allow at the minimum a worker.
  CHECK(parallel_workers(2, 8) == 2);
  CHECK(parallel_workers(5000, 8, 1000) == 5);
  CHECK(parallel_workers(0, 8) == 1);
}

TEST_CASE("parallel_for honours the thread count, and 1 runs on the caller's thread", "[common][parallel]") {
  const auto caller = std::this_thread::get_id();
  bool all_here = true;
  parallel_for(100, 1, [&](std::int64_t, int) { all_here = all_here && std::this_thread::get_id() == caller; });
  CHECK(all_here);
  set_default_threads(1);
  CHECK(default_threads() == 1);
  CHECK(parallel_workers(100, 0) == 1);
  set_default_threads(0);
  CHECK(default_threads() >= 1);
}

TEST_CASE("parallel_for stops at the first failure and rethrows it", "[common][parallel]") {
  std::atomic<std::int64_t> ran{0};
  CHECK_THROWS_WITH(parallel_for(1000000, 2,
                                 [&](std::int64_t i, int) {
                                   ++ran;
                                   if (i == 10) throw std::runtime_error("item 10 failed");
                                 }),
                    "item 10 failed");
  CHECK(ran < 1000000);  // the rest were not started
}
