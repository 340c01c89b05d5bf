#include "util/clock.hpp"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "util/env.hpp"

namespace dg::util {

MissionClock::MissionClock(std::int64_t t0_ns, std::int64_t wall0_ns, double scale)
    : t0_ns_(t0_ns), wall0_ns_(wall0_ns), scale_(scale) {
  if (!(scale > 0.0 && scale <= 1.0)) throw std::invalid_argument("time scale must be in (0, 1]");
}

MissionClock MissionClock::from_env() {
  const char* k = std::getenv("DG_TIME_SCALE");
  const double scale = (k && *k) ? std::stod(k) : 1.0;
  const std::int64_t wall0 = env_int("DG_MISSION_WALL0_NS", 0);
  const std::int64_t t0 = env_int("DG_MISSION_T0_NS", wall0);
  return MissionClock(t0, wall0, scale);
}

std::int64_t MissionClock::wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::int64_t MissionClock::now_ns() const {
  const double elapsed = static_cast<double>(wall_ns() - wall0_ns_);
  return t0_ns_ + static_cast<std::int64_t>(std::llround(scale_ * elapsed));
}

std::int64_t MissionClock::to_wall_ns(std::int64_t mission_ns) const {
  return static_cast<std::int64_t>(std::llround(static_cast<double>(mission_ns) / scale_));
}

std::uint64_t unique_event_id(std::uint64_t low) {
  return (static_cast<std::uint64_t>(MissionClock::wall_ns()) & ~0xFFFFull) | (low & 0xFFFFull);
}

}  // namespace dg::util
