#pragma once
// When a process takes itself as cut off from a peer it needs (docs/decisions.md D59): the swarm
// reaches it, yet for a while it has had nothing from the peer and no writer of the peer's topic
// matched. Over DDS-Security a pair of participants whose key exchange stalled never match (Fast DDS
// 2.9.1, docs/security.md), and a new participant pairs up afresh: so the process exits
// (util::kExitUnheard) to be started again. dg-guidance watches dg-paas's assignments and the
// operator's goal so, dg-agent the assignments and dg-guidance's DVS, and sim::CutOff its drones'
// plans. A peer heard once is waited for however long it then takes (it stalled or died, and comes
// back), and so is one whose writer is matched (it has nothing to say yet: a dg-paas waiting for a
// shape).
#include <cstdint>
#include <optional>

namespace dg::util {

class PeerWatch {
 public:
  explicit PeerWatch(double window_s);

  // Once per loop: whether the swarm reaches the process (the agents' plans arrive), how many of
  // the peer's writers are matched now, and whether anything of the peer has arrived.
  void update(std::int64_t now_ns, bool swarm_heard, int peer_writers, bool peer_heard);
  bool cut_off(std::int64_t now_ns) const;

 private:
  std::int64_t window_ns_;
  std::optional<std::int64_t> since_ns_;  // since when the swarm is heard and the peer is not
};

}  // namespace dg::util
