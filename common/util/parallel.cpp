#include "util/parallel.hpp"

namespace dg::util {

WorkerPool::WorkerPool(int threads) {
  const int n = threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  for (int k = 1; k < n; ++k) workers_.emplace_back([this] { work(); });
}

WorkerPool::~WorkerPool() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void WorkerPool::for_each(std::size_t n, const std::function<void(std::size_t)>& f) {
  if (n == 0) return;
  std::unique_lock<std::mutex> lock(mutex_);
  f_ = &f;
  n_ = n;
  next_ = 0;
  error_ = nullptr;
  ++loop_;
  lock.unlock();
  wake_.notify_all();
  lock.lock();
  drain_locked(lock);
  done_.wait(lock, [this] { return next_ >= n_ && running_ == 0; });
  f_ = nullptr;
  if (error_) std::rethrow_exception(error_);
}

void WorkerPool::drain_locked(std::unique_lock<std::mutex>& lock) {
  while (next_ < n_) {
    const std::size_t i = next_++;
    ++running_;
    lock.unlock();
    try {
      (*f_)(i);
    } catch (...) {
      const std::lock_guard<std::mutex> guard(mutex_);
      if (!error_) error_ = std::current_exception();
    }
    lock.lock();
    --running_;
  }
  if (running_ == 0) done_.notify_all();
}

void WorkerPool::work() {
  std::uint64_t seen = 0;
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] { return stop_ || (loop_ != seen && f_ && next_ < n_); });
    if (stop_) return;
    seen = loop_;
    drain_locked(lock);
  }
}

}  // namespace dg::util
