#include "formation/paas_host.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "util/clock.hpp"

namespace dg::formation {

PaasHost::PaasHost(std::optional<Shape> shape, FormationParams params, double silent_s)
    : params_(std::move(params)), silent_s_(silent_s) {
  if (shape) paas_.emplace(std::move(*shape), params_);
}

bool PaasHost::on_event(const SwarmEvent& event) {
  if (!paas_) {
    spdlog::warn("event {} before any shape: ignored (start dg-paas with --shape)", event.id);
    return false;
  }
  const bool applied = paas_->apply(event);
  changed_ = changed_ || applied;
  return applied;
}

void PaasHost::on_shape(Shape shape, double width) {
  spdlog::info("shape is now '{}' ({} layers, width {} m)", shape.name(), shape.layers().size(), width);
  if (!paas_) paas_.emplace(shape, params_);
  paas_->set_shape(std::move(shape), width);
  changed_ = true;
}

void PaasHost::on_trajectory(int id, traj::Trajectory plan, std::int64_t now_ns) {
  plans_.insert_or_assign(id, std::move(plan));
  heard_ns_[id] = now_ns;
}

void PaasHost::on_lost(int id) {
  lost_.insert(id);
  plans_.erase(id);
  heard_ns_.erase(id);
}

void PaasHost::on_dvs(traj::Trajectory dvs) { dvs_ = std::move(dvs); }

std::vector<int> PaasHost::silent(std::int64_t now_ns) {
  const std::int64_t silent_ns = util::to_ns(silent_s_);
  for (auto it = heard_ns_.begin(); it != heard_ns_.end();) {
    if (now_ns - it->second <= silent_ns) {
      ++it;
      continue;
    }
    lost_.insert(it->first);
    plans_.erase(it->first);
    it = heard_ns_.erase(it);
  }
  std::vector<int> gone;
  const std::vector<int> members = paas_ ? paas_->agents() : std::vector<int>{};
  for (int id : lost_)
    if (std::binary_search(members.begin(), members.end(), id)) gone.push_back(id);
  lost_.clear();
  return gone;
}

const Assignment* PaasHost::step(std::int64_t now_ns) {
  if (!changed_ || !paas_ || paas_->agents().empty()) return nullptr;
  changed_ = false;
  std::map<int, Eigen::Vector3d> positions;
  for (const auto& [id, t] : plans_) positions[id] = t.position(t.local_time(now_ns));
  std::optional<DvsState> dvs;  // none yet: PAAS centres the slots on the swarm
  if (dvs_) {
    const Dvs d = dvs_at(*dvs_, now_ns);
    dvs = DvsState{d.p_W, std::nullopt, d.alpha};
  }
  try {
    return &paas_->recompute(positions, dvs);
  } catch (const FormationError& e) {
    spdlog::error("no new assignment, the last one stays: {}", e.what());
    return nullptr;
  }
}

}  // namespace dg::formation
