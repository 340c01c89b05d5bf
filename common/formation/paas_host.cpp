#include "formation/paas_host.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <limits>

#include "limits/limits.hpp"
#include "util/clock.hpp"

namespace dg::formation {

PaasHost::PaasHost(std::optional<Shape> shape, FormationParams params, Liveness liveness)
    : params_(std::move(params)), liveness_(liveness) {
  if (shape) paas_.emplace(std::move(*shape), params_);
}

bool PaasHost::on_event(const SwarmEvent& event) {
  if (!paas_) {
    if (held_.size() < static_cast<std::size_t>(limits::kMaxEvents)) {
      spdlog::info("event {} before any shape: held until one comes", event.id);
      held_.push_back(event);
    } else {
      spdlog::warn("event {} before any shape, with {} held already: dropped", event.id, held_.size());
    }
    return false;
  }
  const bool applied = paas_->apply(event);
  changed_ = changed_ || applied;
  if (applied && event.kind == SwarmEvent::Kind::Join)
    for (int id : event.agents) {
      lost_.erase(id);  // its writer's loss was of an earlier life
      joined_awake_ns_[id] = awake_ns_;
    }
  if (applied && !inferred_leave(event))
    for (int id : event.agents) gone_t0_ns_.erase(id);  // commanded: not for this host to bring back
  return applied;
}

bool PaasHost::on_shape(Shape shape, double width) {
  const std::string name = shape.name();
  try {
    // Counted over the drones heard: JOINs of drones that do not exist must not let in a shape the
    // real ones cannot form once those have left.
    std::size_t heard = 0;
    if (paas_)
      for (int id : paas_->agents()) heard += present_.count(id);
    if (heard > 0 && heard < shape.layers().size())
      throw FormationError("its " + std::to_string(shape.layers().size()) +
                           " layers need at least as many drones, and " + std::to_string(heard) + " fly");
    if (paas_) {
      paas_->set_shape(std::move(shape), width);
    } else {
      Paas first(shape, params_);
      first.set_shape(std::move(shape), width);
      paas_.emplace(std::move(first));
    }
  } catch (const FormationError& e) {
    spdlog::warn("shape '{}' refused, the shape stays{}: {}", name, paas_ ? " '" + paas_->shape().name() + "'" : "",
                 e.what());
    return false;
  }
  changed_ = true;
  std::vector<SwarmEvent> held;
  held.swap(held_);
  for (const SwarmEvent& e : held) on_event(e);
  return true;
}

void PaasHost::on_trajectory(int id, traj::Trajectory plan) {
  if (const auto it = plans_.find(id); it != plans_.end() && it->second.t0_ns() > plan.t0_ns()) return;  // late
  on_heard(id);
  plans_.insert_or_assign(id, std::move(plan));
  heard_awake_ns_[id] = awake_ns_;
  lost_.erase(id);  // a writer heard again has its liveliness back
}

void PaasHost::on_heard(int id) {
  if (!present_.insert(id).second) return;
  if (paas_ && paas_->is_agent(id)) changed_ = true;  // a joiner heard: its slot
}

void PaasHost::on_lost(int id) { lost_.insert(id); }

void PaasHost::on_dvs(traj::Trajectory dvs) { dvs_ = std::move(dvs); }

std::vector<SwarmEvent> PaasHost::liveness(std::int64_t now_ns) {
  if (last_now_ns_) awake_ns_ += std::clamp<std::int64_t>(now_ns - *last_now_ns_, 0, kMaxAwakeStep);
  last_now_ns_ = now_ns;
  std::vector<SwarmEvent> out;
  for (auto gone = gone_t0_ns_.begin(); gone != gone_t0_ns_.end();) {
    const auto it = plans_.find(gone->first);
    if (it == plans_.end() || it->second.t0_ns() <= gone->second || lost_.count(gone->first)) {
      ++gone;
      continue;
    }
    const traj::Trajectory& plan = it->second;
    out.push_back(
        {0, SwarmEvent::Kind::Join, {gone->first}, {plan.position(plan.local_time(now_ns))}, kReasonPlannerBack});
    gone = gone_t0_ns_.erase(gone);
  }
  std::int64_t newest = std::numeric_limits<std::int64_t>::min();
  for (const auto& [id, plan] : plans_) newest = std::max(newest, plan.t0_ns());
  const std::int64_t silent_ns = util::to_ns(liveness_.silent_s), unheard_ns = util::to_ns(liveness_.unheard_s);
  const std::vector<int> members = paas_ ? paas_->agents() : std::vector<int>{};
  std::vector<int> never_heard;
  for (int id : members) {
    if (gone_t0_ns_.count(id)) continue;  // its LEAVE is on its way
    const auto it = plans_.find(id);
    if (it == plans_.end()) {
      const auto joined = joined_awake_ns_.find(id);
      if (joined == joined_awake_ns_.end() || awake_ns_ - joined->second <= unheard_ns) continue;
      gone_t0_ns_[id] = std::numeric_limits<std::int64_t>::min();  // any plan brings it back
      never_heard.push_back(id);
      continue;
    }
    const std::int64_t unheard_for = awake_ns_ - heard_awake_ns_.at(id);
    const bool silent = newest - it->second.t0_ns() > silent_ns && unheard_for > silent_ns;
    // A lease that ran out while this host stalled says nothing: its timer is this host's.
    const bool lost = lost_.count(id) && unheard_for > silent_ns / 2;
    if (!silent && !lost) continue;
    gone_t0_ns_[id] = it->second.t0_ns();
    out.push_back({0, SwarmEvent::Kind::Leave, {id}, {}, kReasonPlannerLost});
  }
  // As few LEAVEs as the event limit allows: 500 joiners that never came are two events, not 500.
  for (std::size_t i = 0; i < never_heard.size(); i += limits::kMaxEventAgents) {
    const auto end = never_heard.begin() + static_cast<long>(std::min(never_heard.size(), i + limits::kMaxEventAgents));
    out.push_back(
        {0, SwarmEvent::Kind::Leave, {never_heard.begin() + static_cast<long>(i), end}, {}, kReasonNeverHeard});
  }
  return out;
}

const Assignment* PaasHost::step(std::int64_t now_ns) {
  if (!changed_ || !paas_ || paas_->agents().empty()) return nullptr;
  std::set<int> unheard;
  for (int id : paas_->agents()) {
    if (present_.count(id)) continue;
    const auto joined = joined_awake_ns_.find(id);
    if (joined != joined_awake_ns_.end() && awake_ns_ - joined->second < util::to_ns(liveness_.admit_s))
      return nullptr;  // its first plan may yet come
    unheard.insert(id);
  }
  if (unheard.size() == paas_->agents().size()) return nullptr;  // nobody to assign yet
  changed_ = false;
  std::map<int, Eigen::Vector3d> positions;
  for (const auto& [id, t] : plans_) positions[id] = t.position(t.local_time(now_ns));
  std::optional<DvsState> dvs;  // none yet: PAAS centres the slots on the swarm
  if (dvs_) {
    const Dvs d = dvs_at(*dvs_, now_ns);
    dvs = DvsState{d.p_W, std::nullopt, d.alpha};
  }
  try {
    return &paas_->recompute(positions, dvs, unheard);
  } catch (const FormationError& e) {
    spdlog::error("no new assignment, the last one stays: {}", e.what());
    return nullptr;
  }
}

}  // namespace dg::formation
