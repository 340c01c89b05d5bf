#pragma once
// PX4 stamps its messages with microseconds since its boot; the swarm with mission time
// (util/clock.hpp). The bridge maps one onto the other by the offset between a sample's stamp and
// when it was heard: the smallest offset over a sliding window is the one of the fastest delivery,
// so a late sample does not move the map, and the window follows a slow drift of PX4's clock. A
// stamp that goes back by more than a second is a reboot of PX4: the map starts over.
#include <cstdint>
#include <deque>
#include <utility>

namespace dg::px4 {

class BootClock {
 public:
  explicit BootClock(double window_s);

  // A PX4 sample stamped `px4_us` heard at mission time `heard_ns`.
  void observe(std::uint64_t px4_us, std::int64_t heard_ns);
  bool synced() const { return !window_.empty(); }
  // Only when synced().
  std::int64_t to_mission_ns(std::uint64_t px4_us) const;
  std::uint64_t to_px4_us(std::int64_t mission_ns) const;  // 0 before PX4's boot

 private:
  std::int64_t window_ns_;
  std::uint64_t last_us_ = 0;
  // (heard_ns, offset_ns) with increasing heard_ns and offsets: the front is the window's smallest.
  std::deque<std::pair<std::int64_t, std::int64_t>> window_;
};

}  // namespace dg::px4
