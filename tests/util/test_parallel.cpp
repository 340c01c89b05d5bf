// The worker pool the runner and the gap benchmark rely on: every iteration runs exactly once,
// loops can follow each other on the same pool, and a throwing iteration reaches the caller
// without losing the others.
#include <gtest/gtest.h>

#include <atomic>
#include <functional>
#include <stdexcept>
#include <thread>
#include <vector>

#include "util/parallel.hpp"

namespace dg::util {
namespace {

TEST(WorkerPool, EveryIterationRunsOnceOnSeveralThreads) {
  WorkerPool pool(3);
  EXPECT_EQ(pool.threads(), 3);
  for (int loop = 0; loop < 200; ++loop) {
    std::vector<std::atomic<int>> runs(97);
    std::vector<std::thread::id> ids(runs.size());
    pool.for_each(runs.size(), [&](std::size_t i) {
      ++runs[i];
      ids[i] = std::this_thread::get_id();
    });
    for (const auto& r : runs) ASSERT_EQ(r.load(), 1) << "loop " << loop;
  }
  pool.for_each(0, [](std::size_t) { FAIL() << "no iteration of an empty loop"; });
}

TEST(WorkerPool, WorkersTakePartWhenTheCallerIsBusy) {
  WorkerPool pool(2);
  std::atomic<int> inside{0}, both{0};
  pool.for_each(2, [&](std::size_t) {
    ++inside;
    for (int spin = 0; spin < 2'000'000 && inside.load() < 2; ++spin) std::this_thread::yield();
    if (inside.load() == 2) ++both;
  });
  EXPECT_EQ(both.load(), 2) << "the two iterations ran at the same time";
}

TEST(WorkerPool, OnOneThreadTasksRunInOrder) {
  WorkerPool pool(1);
  std::vector<int> order;
  std::vector<std::function<void()>> tasks;
  for (int i = 0; i < 5; ++i) tasks.emplace_back([&order, i] { order.push_back(i); });
  pool.run(tasks);
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3, 4}));
}

TEST(WorkerPool, AnExceptionReachesTheCallerAfterTheOtherIterations) {
  for (const int threads : {1, 2, 4}) {
    WorkerPool pool(threads);
    std::atomic<int> done{0};
    EXPECT_THROW(pool.for_each(50,
                               [&](std::size_t i) {
                                 if (i == 7) throw std::runtime_error("seven");
                                 ++done;
                               }),
                 std::runtime_error);
    EXPECT_EQ(done.load(), 49) << threads << " threads";
    std::atomic<int> again{0};
    pool.for_each(10, [&](std::size_t) { ++again; });
    EXPECT_EQ(again.load(), 10) << "the pool still works";
  }
}

}  // namespace
}  // namespace dg::util
