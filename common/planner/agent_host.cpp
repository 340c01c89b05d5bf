#include "planner/agent_host.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "formation/outline.hpp"
#include "planner/safety.hpp"
#include "util/clock.hpp"

namespace dg::planner {

using util::to_ns;

AgentHost::AgentHost(std::vector<int> ids, AgentParams agent, HostParams params)
    : ids_(std::move(ids)), agent_params_(std::move(agent)), params_(params) {
  if (!(params_.rate_hz > 0.0) || !(params_.lead_s >= 0.0) || params_.max_pending_scans < 1)
    throw std::invalid_argument("AgentHost: rate_hz must be > 0, lead_s >= 0 and max_pending_scans >= 1");
  std::sort(ids_.begin(), ids_.end());
  for (int id : ids_) drones_.emplace(id, Drone{Agent(id, agent_params_), std::nullopt, 0, {}, std::nullopt, 0});
}

void AgentHost::on_assignment(formation::Assignment assignment) {
  heard_swarm_ = true;
  outline_ = formation::outline_agents(assignment);
  assignment_ = std::move(assignment);
}

void AgentHost::on_dvs(traj::Trajectory dvs, std::int64_t now_ns) {
  heard_swarm_ = true;
  dvs_ = std::move(dvs);
  dvs_received_ns_ = now_ns;
}

void AgentHost::on_event(const formation::SwarmEvent& event, std::int64_t now_ns) {
  heard_swarm_ = true;
  index_.cover(now_ns);
  for (std::size_t i = 0; i < event.agents.size(); ++i) {
    const int id = event.agents[i];
    if (event.kind == formation::SwarmEvent::Kind::Join) {
      if (hosted(id)) joined_.insert(id);
      left_.erase(id);
      unheard_planned_since_.erase(id);
      if (!heard_.count(id) && i < event.positions.size())  // a brake from rest: held from now on (a_max is moot)
        unheard_[id] =
            brake_trajectory({event.positions[i], Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()}, 1.0, now_ns);
      refresh(id);
      continue;
    }
    if (formation::inferred_leave(event)) {
      if (hosted(id)) unheard_planned_since_.emplace(id, std::nullopt);
      // Its planner fell silent and its vehicle flies on: on the last plan, then still at its end.
      for (auto* plans : {&published_, &heard_})
        if (const auto it = plans->find(id); it != plans->end()) it->second = held_at_end(it->second);
      refresh(id);
      continue;
    }
    left_.insert(id);
    joined_.erase(id);
    unheard_planned_since_.erase(id);
    heard_.erase(id);
    published_.erase(id);
    unheard_.erase(id);
    // A hosted leaver starts afresh if it rejoins: a new map, no odometry until its vehicle reports.
    if (auto it = drones_.find(id); it != drones_.end()) {
      const std::uint64_t dropped = it->second.scans_dropped;
      it->second = Drone{Agent(id, agent_params_), std::nullopt, 0, {}, std::nullopt, dropped};
    }
    refresh(id);
  }
  if (joined_.empty())
    joined_ns_.reset();
  else if (!joined_ns_)
    joined_ns_ = now_ns;
}

void AgentHost::on_trajectory(int id, traj::Trajectory plan, std::int64_t now_ns) {
  heard_swarm_ = true;
  if (left_.count(id)) return;  // still in flight when its LEAVE came
  index_.cover(now_ns);
  if (!hosted(id))
    for (const int mine : crossed(id, plan, now_ns)) queue_.crossed_by_received(mine);
  heard_.insert_or_assign(id, std::move(plan));
  unheard_.erase(id);
  refresh(id);
}

void AgentHost::on_odometry(int id, const State& state, std::int64_t stamp_ns) {
  const auto it = drones_.find(id);
  if (it != drones_.end()) odometry_ns_ = std::max(odometry_ns_.value_or(stamp_ns), stamp_ns);
  if (it == drones_.end() || left_.count(id) || (it->second.odom && stamp_ns < it->second.odom_ns)) return;
  const bool first = !it->second.odom;
  it->second.odom = state;
  it->second.odom_ns = stamp_ns;
  if (first) refresh(id);  // a joiner's plan at rest gives way to its own
}

void AgentHost::on_scan(int id, map::Cloud scan) {
  const auto it = drones_.find(id);
  if (it == drones_.end() || left_.count(id)) return;
  auto& pending = it->second.scans;
  if (pending.size() == static_cast<std::size_t>(params_.max_pending_scans)) {
    pending.erase(pending.begin());
    ++it->second.scans_dropped;
  }
  pending.push_back(std::move(scan));
}

void AgentHost::tick(std::int64_t now_ns) {
  const std::int64_t period = to_ns(1.0 / params_.rate_hz);
  if (last_tick_ns_ && now_ns - *last_tick_ns_ > 2 * period) settle_until_ns_ = now_ns + period;
  last_tick_ns_ = now_ns;
  if (!next_cycle_ns_) next_cycle_ns_ = now_ns + period;
  if (now_ns < *next_cycle_ns_) return;
  next_cycle_ns_ = std::max(*next_cycle_ns_ + period, now_ns);
  start_cycle();
}

void AgentHost::start_cycle(const std::set<int>& skipped) { queue_.start_cycle(ids_, skipped); }

std::optional<int> AgentHost::next(std::int64_t now_ns) {
  if (now_ns < settle_until_ns_) return std::nullopt;
  const std::int64_t timeout = to_ns(params_.vehicle_timeout_s);
  while (const auto id = queue_.next()) {
    const Drone& d = drones_.at(*id);
    if (!left_.count(*id) && d.odom && now_ns - d.odom_ns <= timeout) return id;  // no odometry yet: not joined
  }
  return std::nullopt;
}

std::vector<map::Cloud> AgentHost::sense(int id, std::int64_t now_ns) {
  Drone& d = drones_.at(id);
  std::vector<map::Cloud> out;
  const bool on_outline = outline_.count(id) > 0;
  for (const map::Cloud& scan : d.scans)
    if (auto fov =
            d.agent.sense(now_ns, scan.origin, scan.points, d.odom ? d.odom->v : Eigen::Vector3d::Zero(), on_outline))
      out.push_back(std::move(*fov));
  d.scans.clear();
  return out;
}

void AgentHost::refresh(int id) {
  traj::Trajectory plan;
  if (const auto p = published_.find(id); p != published_.end())
    plan = p->second;  // newer than its echo
  else if (const auto h = heard_.find(id); h != heard_.end())
    plan = h->second;  // a plan heard comes before one at rest
  else if (const auto u = unheard_.find(id); u != unheard_.end() && (!hosted(id) || !drones_.at(id).odom))
    plan = u->second;
  index_.set(id, std::move(plan));
}

std::vector<int> AgentHost::crossed(int id, const traj::Trajectory& plan, std::int64_t now_ns) const {
  // plans_conflict samples each plan from now_ns to its end, or at its end once it is over.
  std::vector<int> near, out;
  index_.near(plan, 2.0 * agent_params_.planner.r_a, std::min(now_ns, index_.first_end_ns()),
              std::max(now_ns, index_.last_end_ns()), id, near);
  for (const int other : near)
    if (const auto it = published_.find(other);
        it != published_.end() && plans_conflict(it->second, plan, now_ns, agent_params_.planner))
      out.push_back(other);
  return out;
}

template <class Plan>
Replan AgentHost::replan_with(int id, std::int64_t now_ns, Plan&& plan) {
  Drone& d = drones_.at(id);
  Replan out;
  out.id = id;
  out.clouds = sense(id, now_ns);
  out.t0_ns = now_ns + to_ns(params_.lead_s);
  index_.cover(now_ns);
  out.result = plan(d, out.t0_ns, index_);
  ++stats_.plans;
  if (d.last_t0) stats_.intervals_s.push_back(1e-9 * static_cast<double>(out.t0_ns - *d.last_t0));
  d.last_t0 = out.t0_ns;
  if (const auto it = unheard_planned_since_.find(id); it != unheard_planned_since_.end() && !it->second)
    it->second = out.t0_ns;
  published_[id] = out.result.trajectory;
  unheard_.erase(id);
  refresh(id);
  for (const int other : crossed(id, out.result.trajectory, out.t0_ns)) queue_.crossed_by_hosted(other);
  return out;
}

Replan AgentHost::replan(int id, std::int64_t now_ns) {
  const bool dvs_fresh = dvs_ && now_ns - dvs_received_ns_ < to_ns(params_.dvs_timeout_s);
  return replan_with(id, now_ns, [&](Drone& d, std::int64_t t0, const SwarmIndex& others) {
    return d.agent.plan(t0, *d.odom, assignment_ ? &*assignment_ : nullptr, dvs_fresh ? &*dvs_ : nullptr, others);
  });
}

Replan AgentHost::replan_to_goal(int id, std::int64_t now_ns, const GlobalPath& path) {
  return replan_with(id, now_ns, [&](Drone& d, std::int64_t t0, const SwarmIndex& others) {
    return d.agent.plan_to_goal(t0, *d.odom, assignment_ ? &*assignment_ : nullptr, path, others);
  });
}

HostStats AgentHost::stats() const {
  HostStats s = stats_;
  for (const auto& [id, d] : drones_) s.scans_dropped += d.scans_dropped;
  return s;
}

std::vector<int> AgentHost::unheard_by_ground(std::int64_t now_ns) const {
  std::vector<int> out;
  for (const auto& [id, since] : unheard_planned_since_) {
    const std::optional<std::int64_t>& last = drones_.at(id).last_t0;
    if (since && now_ns - *since >= to_ns(params_.unheard_restart_s) && now_ns - *last <= to_ns(2.0 / params_.rate_hz))
      out.push_back(id);
  }
  return out;
}

void AgentHost::on_vehicle_writers(int matched, std::int64_t now_ns) {
  if (!started_ns_) started_ns_ = now_ns;
  if (matched == 0)
    vehicles_matched_ns_.reset();
  else if (!vehicles_matched_ns_)
    vehicles_matched_ns_ = now_ns;
}

bool AgentHost::deaf(std::int64_t now_ns) const {
  const std::int64_t window = to_ns(params_.unheard_restart_s);
  if (!heard_swarm_) return started_ns_ && now_ns - *started_ns_ >= to_ns(params_.silent_start_s);
  if (!joined_ns_) return false;
  std::int64_t since = *joined_ns_;
  if (odometry_ns_) {
    if (!vehicles_matched_ns_) return false;
    since = std::max({since, *vehicles_matched_ns_, *odometry_ns_});
  }
  return now_ns - since >= window;
}

void AgentHost::solved(const Replan& replan, std::int64_t solved_ns) {
  if (solved_ns <= replan.t0_ns) return;
  ++stats_.late_plans;
  stats_.latest_s = std::max(stats_.latest_s, 1e-9 * static_cast<double>(solved_ns - replan.t0_ns));
}

}  // namespace dg::planner
