#pragma once
// The mission clock (design.md §5): every process stamps and evaluates trajectories on it, so a delayed
// message is still evaluated at the right instant. t = t0 + k * (wall - wall0), k = time scale <= 1
// lets a large emulated swarm run slower than real time. Without a configuration it is wall time.
#include <cmath>
#include <cstdint>

namespace dg::util {

// Seconds (a parameter, a period) as the nanoseconds mission time is counted in, rounded.
inline std::int64_t to_ns(double seconds) { return std::llround(1e9 * seconds); }

class MissionClock {
 public:
  // Mission time equals CLOCK_REALTIME in ns.
  MissionClock() = default;
  // Mission time is t0_ns at wall time wall0_ns and advances at `scale` mission seconds per wall second.
  MissionClock(std::int64_t t0_ns, std::int64_t wall0_ns, double scale);
  // From DG_MISSION_T0_NS, DG_MISSION_WALL0_NS and DG_TIME_SCALE (set by dg-launch for every process),
  // falling back to wall time. Throws std::invalid_argument on malformed values.
  static MissionClock from_env();

  std::int64_t now_ns() const;
  double now_s() const { return 1e-9 * static_cast<double>(now_ns()); }
  double scale() const { return scale_; }
  // Wall-clock duration in ns that corresponds to `mission_ns` of mission time.
  std::int64_t to_wall_ns(std::int64_t mission_ns) const;

  static std::int64_t wall_ns();

 private:
  std::int64_t t0_ns_ = 0;
  std::int64_t wall0_ns_ = 0;
  double scale_ = 1.0;
};

// An event id unique across processes and runs: wall time in ns with `low` in the 16 low bits (a pid,
// an agent id), so two processes issuing events in the same microsecond still differ.
std::uint64_t unique_event_id(std::uint64_t low);

}  // namespace dg::util
