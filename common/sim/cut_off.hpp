#pragma once
// When a dg-sim takes itself as cut off (decisions.md D59): for a window, its drones have joined and
// none ever got a plan, or a drone of its own that dg-paas assigned has never joined here (it missed
// the operator's JOIN). Either way its drones still wait where they joined, or never entered, so a
// new participant loses nothing of them. It cannot tell a planner not paired from one not planning
// (no matched-writer test), hence a window longer than its planner host's own.
#include <cstdint>
#include <optional>
#include <set>
#include <string>

#include "util/peer_watch.hpp"

namespace dg::sim {

class CutOff {
 public:
  explicit CutOff(double window_s);

  void on_join(int id);      // a drone of its own joined here
  void on_assigned(int id);  // dg-paas assigned a drone of its own
  // Once per loop: whether any of its drones is here, whether any plan for them has arrived.
  void update(std::int64_t now_ns, bool flying, bool planned);
  // Why it is cut off at now_ns; empty while it is not.
  std::optional<std::string> why(std::int64_t now_ns) const;

 private:
  util::PeerWatch planner_, operator_join_;
  std::set<int> assigned_, joined_;  // ever: dg-paas assigns a drone never heard no more after 5 s
};

}  // namespace dg::sim
