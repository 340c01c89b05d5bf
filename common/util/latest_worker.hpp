#pragma once
// Work whose cost the sender of an input chooses (a shape's validation, a map's decoding) on a
// thread of its own, so that neither a DDS listener thread nor a service's main loop waits on it.
// Only the newest input matters, as each shape or map replaces the one before: an input posted while
// another is being worked on replaces any still waiting, which is counted as superseded.
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>

namespace dg::util {

template <class In>
class LatestWorker {
 public:
  explicit LatestWorker(std::function<void(In&)> work) : work_(std::move(work)), thread_([this] { loop(); }) {}
  // Finishes the input being worked on; one still waiting is dropped.
  ~LatestWorker() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_one();
    thread_.join();
  }
  LatestWorker(const LatestWorker&) = delete;
  LatestWorker& operator=(const LatestWorker&) = delete;

  void post(In in) {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      if (next_) ++superseded_;
      next_ = std::move(in);
    }
    wake_.notify_one();
  }

  std::uint64_t superseded() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return superseded_;
  }

 private:
  void loop() {
    for (;;) {
      std::optional<In> in;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [this] { return stop_ || next_.has_value(); });
        if (stop_) return;
        in.swap(next_);
      }
      work_(*in);
    }
  }

  std::function<void(In&)> work_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<In> next_;
  std::uint64_t superseded_ = 0;
  bool stop_ = false;
  std::thread thread_;  // last: it starts once the members it uses exist
};

}  // namespace dg::util
