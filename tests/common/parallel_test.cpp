#include <catch2/catch.hpp>

#include <atomic>
#include <stdexcept>
#include <string>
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

TEST_CASE("parallel_in_order consumes every item in order, as soon as it is ready, never more than the window ahead",
          "[common][parallel]") {
  for (const int threads : {1, 3}) {
    const std::int64_t count = 500, window = 6;
    std::vector<std::int64_t> slots(static_cast<size_t>(window), -1), consumed;
    std::atomic<std::int64_t> consumed_count{0}, worst_lead{0};
    parallel_in_order(
        count, threads, window,
        [&](std::int64_t i, int) {
          // What the window promises: consume(i - window) has returned before produce(i).
          const std::int64_t lead = i - consumed_count.load();
          std::int64_t seen = worst_lead.load();
          while (lead > seen && !worst_lead.compare_exchange_weak(seen, lead)) {
          }
          slots[static_cast<size_t>(i % window)] = i;
        },
        [&](std::int64_t i) {
          consumed.push_back(slots[static_cast<size_t>(i % window)]);
          ++consumed_count;
        });
    INFO("threads " << threads);
    REQUIRE(consumed.size() == static_cast<size_t>(count));
    for (std::int64_t i = 0; i < count; ++i) REQUIRE(consumed[static_cast<size_t>(i)] == i);
    CHECK(worst_lead < window);
  }
  // With one worker each item is consumed before the next is produced.
  std::vector<std::string> trace;
  parallel_in_order(
      3, 1, 4, [&](std::int64_t i, int) { trace.push_back("p" + std::to_string(i)); },
      [&](std::int64_t i) { trace.push_back("c" + std::to_string(i)); });
  CHECK(trace == std::vector<std::string>{"p0", "c0", "p1", "c1", "p2", "c2"});
}

TEST_CASE("parallel_in_order stops at the first failure on either side and rethrows it", "[common][parallel]") {
  std::atomic<std::int64_t> produced{0};
  CHECK_THROWS_WITH(parallel_in_order(
                        100000, 2, 8,
                        [&](std::int64_t i, int) {
                          ++produced;
                          if (i == 20) throw std::runtime_error("item 20 failed");
                        },
                        [](std::int64_t) {}),
                    "item 20 failed");
  CHECK(produced < 100000);
  std::int64_t last_consumed = -1;
  CHECK_THROWS_WITH(parallel_in_order(
                        100000, 2, 8, [](std::int64_t, int) {},
                        [&](std::int64_t i) {
                          if (i == 30) throw std::runtime_error("commit 30 failed");
                          last_consumed = i;
                        }),
                    "commit 30 failed");
  CHECK(last_consumed == 29);
}
