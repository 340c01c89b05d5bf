#include "guidance/paas_watch.hpp"

namespace dg::guidance {

PaasWatch::PaasWatch(double window_s) : window_ns_(static_cast<std::int64_t>(1e9 * window_s)) {}

void PaasWatch::update(std::int64_t now_ns, std::uint64_t trajectories_heard, int assignment_writers, bool assigned) {
  if (assigned || assignment_writers > 0 || trajectories_heard == 0)
    since_ns_.reset();
  else if (!since_ns_)
    since_ns_ = now_ns;
}

bool PaasWatch::cut_off(std::int64_t now_ns) const { return since_ns_ && now_ns - *since_ns_ >= window_ns_; }

}  // namespace dg::guidance
