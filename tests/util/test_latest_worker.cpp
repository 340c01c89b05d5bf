#include "util/latest_worker.hpp"

#include <gtest/gtest.h>

#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

namespace dg::util {
namespace {

// dg-paas's shapes: the listener posts and goes back to reading trajectories while a shape is
// validated; of the shapes sent meanwhile, only the newest is worked on.
TEST(LatestWorker, PostingNeverWaitsForTheWorkAndOnlyTheNewestWaitingInputIsWorkedOn) {
  std::mutex mutex;
  std::condition_variable changed;
  bool started = false, release = false;
  std::vector<int> done;
  std::thread::id worker;
  {
    LatestWorker<int> work([&](int& v) {
      std::unique_lock<std::mutex> lock(mutex);
      worker = std::this_thread::get_id();
      started = true;
      changed.notify_all();
      if (v == 1) changed.wait(lock, [&] { return release; });
      done.push_back(v);
      changed.notify_all();
    });
    work.post(1);
    {
      std::unique_lock<std::mutex> lock(mutex);
      changed.wait(lock, [&] { return started; });
    }
    work.post(2);  // while 1 is still being worked on
    work.post(3);
    EXPECT_EQ(work.superseded(), 1u);
    {
      std::unique_lock<std::mutex> lock(mutex);
      release = true;
      changed.notify_all();
      changed.wait(lock, [&] { return done.size() == 2; });
    }
    EXPECT_EQ(done, (std::vector<int>{1, 3}));
    EXPECT_NE(worker, std::this_thread::get_id());
  }
}

TEST(LatestWorker, StopsWithNothingPosted) {
  int calls = 0;
  {
    LatestWorker<int> work([&](int&) { ++calls; });
  }
  EXPECT_EQ(calls, 0);
}

}  // namespace
}  // namespace dg::util
