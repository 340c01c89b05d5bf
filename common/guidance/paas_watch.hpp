#pragma once
// When dg-guidance takes itself as cut off from dg-paas (docs/decisions.md D59): the agents' plans
// reach it, so the swarm is up, yet for a while it has had no assignment and no assignment writer
// matched. Over DDS-Security a pair of participants whose key exchange stalled never match, and a
// new participant pairs up afresh: so dg-guidance exits (util::kExitUnheard) to be started again.
// A dg-guidance that has an assignment is never cut off: it flies on that one while a dg-paas that
// stalled or died comes back. One with a dg-paas matched waits too (a dg-paas waiting for a shape).
#include <cstdint>
#include <optional>

namespace dg::guidance {

class PaasWatch {
 public:
  explicit PaasWatch(double window_s);

  // Once per planning period: the agent trajectories heard so far, the assignment writers matched
  // now, and whether an assignment has arrived.
  void update(std::int64_t now_ns, std::uint64_t trajectories_heard, int assignment_writers, bool assigned);
  bool cut_off(std::int64_t now_ns) const;

 private:
  std::int64_t window_ns_;
  std::optional<std::int64_t> since_ns_;  // since when the agents are heard and dg-paas is not
};

}  // namespace dg::guidance
