#pragma once
// A fixed set of worker threads for loops whose iterations are independent: the runner's drones
// sense and plan side by side, the gap benchmark's trials run side by side. Results go to slots
// indexed by iteration, so they do not depend on the number of threads or on their timing.
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace dg::util {

class WorkerPool {
 public:
  // threads <= 0: one per core. With 1 everything runs on the calling thread.
  explicit WorkerPool(int threads);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  // f(0) … f(n - 1), on the caller and the workers; returns when all are done. The first exception
  // thrown is rethrown here, after the other iterations have finished.
  void for_each(std::size_t n, const std::function<void(std::size_t)>& f);

  // Every task once, side by side. They are taken in order, so on one thread they run one after
  // the other in order (the runner relies on it: its replans wait for the EDT tasks before them).
  void run(const std::vector<std::function<void()>>& tasks) {
    for_each(tasks.size(), [&](std::size_t i) { tasks[i](); });
  }

  int threads() const { return static_cast<int>(workers_.size()) + 1; }

 private:
  void work();
  // Takes iterations of the current loop until none are left; `lock` holds mutex_ on entry and exit.
  void drain_locked(std::unique_lock<std::mutex>& lock);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, done_;
  const std::function<void(std::size_t)>* f_ = nullptr;
  std::size_t n_ = 0, next_ = 0, running_ = 0;
  std::uint64_t loop_ = 0;  // bumps with each for_each, so a worker joins each loop once
  bool stop_ = false;
  std::exception_ptr error_;
};

}  // namespace dg::util
