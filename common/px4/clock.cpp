#include "px4/clock.hpp"

#include <stdexcept>

#include "util/clock.hpp"

namespace dg::px4 {

BootClock::BootClock(double window_s) : window_ns_(util::to_ns(window_s)) {
  if (!(window_s > 0)) throw std::invalid_argument("the boot clock's window must be > 0 s");
}

void BootClock::observe(std::uint64_t px4_us, std::int64_t heard_ns) {
  if (px4_us + 1'000'000 < last_us_) window_.clear();  // PX4 rebooted
  last_us_ = px4_us;
  const std::int64_t offset = heard_ns - static_cast<std::int64_t>(px4_us) * 1000;
  while (!window_.empty() && window_.back().second >= offset) window_.pop_back();
  window_.emplace_back(heard_ns, offset);
  while (window_.front().first < heard_ns - window_ns_) window_.pop_front();
}

std::int64_t BootClock::to_mission_ns(std::uint64_t px4_us) const {
  return static_cast<std::int64_t>(px4_us) * 1000 + window_.front().second;
}

std::uint64_t BootClock::to_px4_us(std::int64_t mission_ns) const {
  const std::int64_t us = (mission_ns - window_.front().second) / 1000;
  return us > 0 ? static_cast<std::uint64_t>(us) : 0;
}

}  // namespace dg::px4
