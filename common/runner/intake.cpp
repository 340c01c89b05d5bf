#include "runner/intake.hpp"

#include "formation/dvs.hpp"
#include "metrics/metrics.hpp"
#include "util/clock.hpp"
#include "util/process.hpp"

namespace dg::runner {

namespace {
const std::int64_t kTickNs = util::to_ns(metrics::kMaxSamplePeriod);
}  // namespace

void SwarmIntake::state(int agent, const StampedState& s, bool truth) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (truth) true_state_.insert(agent);
  if (truth || !true_state_.count(agent)) drones_[agent] = s;
}

void SwarmIntake::dvs(traj::Trajectory dvs) {
  std::lock_guard<std::mutex> lock(mutex_);
  dvs_ = std::move(dvs);
}

void SwarmIntake::assignment(std::int64_t now_ns, formation::Assignment a) {
  std::lock_guard<std::mutex> lock(mutex_);
  assignments_.emplace_back(now_ns, std::move(a));
}

void SwarmIntake::event(std::int64_t now_ns, formation::SwarmEvent e) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!t0_ns_ && e.kind == formation::SwarmEvent::Kind::Join) t0_ns_ = now_ns;
  for (int id : e.agents)
    if (e.kind == formation::SwarmEvent::Kind::Join)
      joined_.emplace(id, now_ns);
    else if (!formation::inferred_leave(e))
      joined_.erase(id);
  events_.emplace_back(now_ns, std::move(e));
}

std::vector<int> SwarmIntake::unheard(std::int64_t now_ns, double window_s) const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<int> out;
  for (const auto& [id, since] : joined_)
    if (now_ns - since >= util::to_ns(window_s) && !drones_.count(id)) out.push_back(id);
  return out;
}

std::optional<double> SwarmIntake::mission_time(std::int64_t ns) const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!t0_ns_) return std::nullopt;
  return static_cast<double>(ns - *t0_ns_) / 1e9;
}

std::map<int, DroneState> SwarmIntake::states(std::int64_t now_ns) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return states_at(drones_, now_ns);
}

std::int64_t SwarmIntake::samples() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return tick_;
}

std::optional<double> SwarmIntake::advance(std::int64_t now_ns, const std::function<void(double t)>& after_sample) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!t0_ns_) return std::nullopt;
  const auto t_of = [&](std::int64_t ns) { return static_cast<double>(ns - *t0_ns_) / 1e9; };
  // Sample by sample on mission time (the caller may wake late), each after what happened before it.
  for (; *t0_ns_ + tick_ * kTickNs <= now_ns && util::running(); ++tick_) {
    const std::int64_t t_ns = *t0_ns_ + tick_ * kTickNs;
    std::size_t e = 0, a = 0;
    for (; e < events_.size() && events_[e].first <= t_ns; ++e) {
      meter_.event(t_of(events_[e].first), events_[e].second, !first_event_);
      first_event_ = false;
    }
    events_.erase(events_.begin(), events_.begin() + static_cast<long>(e));
    for (; a < assignments_.size() && assignments_[a].first <= t_ns; ++a)
      meter_.assignment(t_of(assignments_[a].first), assignments_[a].second);
    assignments_.erase(assignments_.begin(), assignments_.begin() + static_cast<long>(a));
    meter_.sample(t_of(t_ns), states_at(drones_, t_ns),
                  dvs_ ? std::optional(formation::dvs_at(*dvs_, t_ns)) : std::nullopt);
    if (after_sample) after_sample(t_of(t_ns));
  }
  return tick_ > 0 ? std::optional(t_of(*t0_ns_ + (tick_ - 1) * kTickNs)) : std::nullopt;
}

}  // namespace dg::runner
