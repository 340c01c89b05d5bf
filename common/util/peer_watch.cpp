#include "util/peer_watch.hpp"

#include "util/clock.hpp"

namespace dg::util {

PeerWatch::PeerWatch(double window_s) : window_ns_(to_ns(window_s)) {}

void PeerWatch::update(std::int64_t now_ns, bool swarm_heard, int peer_writers, bool peer_heard) {
  if (peer_heard || peer_writers > 0 || !swarm_heard)
    since_ns_.reset();
  else if (!since_ns_)
    since_ns_ = now_ns;
}

bool PeerWatch::cut_off(std::int64_t now_ns) const { return since_ns_ && now_ns - *since_ns_ >= window_ns_; }

}  // namespace dg::util
