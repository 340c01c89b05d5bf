#include "runner/meter.hpp"

#include <algorithm>
#include <cmath>

namespace dg::runner {

std::map<int, DroneState> states_at(const std::map<int, StampedState>& heard, std::int64_t t_ns, double max_s) {
  std::map<int, DroneState> out;
  for (const auto& [id, h] : heard) {
    const double dt = std::clamp(static_cast<double>(t_ns - h.stamp_ns) / 1e9, -max_s, max_s);
    out[id] = {h.state.p + dt * h.state.v, h.state.v};
  }
  return out;
}

namespace {
constexpr long kRecordEvery = 5;  // samples: states and DVS at 20 Hz
constexpr long kScaleEvery = 10;  // samples: the summary's r(t), alpha(t) at 10 Hz
}  // namespace

MissionMeter::MissionMeter(sim::World world, double r_agent, Eigen::Vector3d goal, MeterSink* sink)
    : recorder_(std::move(world), r_agent), flight_(goal), sink_(sink), goal_(std::move(goal)) {}

void MissionMeter::assignment(double t, const formation::Assignment& a) {
  assignment_ = a;
  awaiting_assignment_ = false;
  if (sink_) sink_->assignment(t, a);
}

void MissionMeter::event(double t, const formation::SwarmEvent& e, bool starts_recovery) {
  using Kind = formation::Membership::Outcome::Kind;
  ++events_;
  if (sink_) sink_->event(t, e);
  const int n_before = static_cast<int>(members_.agents().size());
  const bool join = e.kind == formation::SwarmEvent::Kind::Join;
  const formation::Membership::Outcome out = members_.apply(e);
  if (out.kind == Kind::Repeated) return;
  if (out.kind != Kind::Applied) {  // PAAS made no new assignment for it: nothing to recover
    refused_.push_back({t, join ? "join" : "leave", e.agents, out.reason});
    return;
  }
  for (int id : out.changed) {
    if (join)
      flying_.insert(id);
    else if (!formation::inferred_leave(e))
      flying_.erase(id);
  }
  if (starts_recovery) {
    recovery_.event(t, join ? "join" : "leave", n_before, static_cast<int>(members_.agents().size()));
    awaiting_assignment_ = true;
  }
}

double MissionMeter::sample(double t, const std::map<int, DroneState>& drones,
                            const std::optional<formation::Dvs>& dvs) {
  std::map<int, Eigen::Vector3d> positions;
  for (const auto& [id, d] : drones)
    if (flying_.count(id)) positions[id] = d.p;
  recorder_.add_sample(t, positions);
  // e_dist against the offsets at the assignment's own scale r (metrics.hpp says why).
  std::vector<Eigen::Vector3d> p, offsets;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  bool all_heard = true;  // over DDS a joiner's odometry can come after its assignment
  if (assignment_) {
    for (const auto& slot : assignment_->slots) {
      const auto it = positions.find(slot.agent);
      if (it == positions.end()) {
        all_heard = false;
        continue;
      }
      p.push_back(it->second);
      offsets.push_back(formation::slot_world(*assignment_, slot, {}));
      centroid += it->second;
    }
  }
  if (offsets != scored_offsets_) {
    scored_offsets_ = offsets;
    scored_diameter_ = metrics::diameter(offsets);
  }
  e_dist_ = p.empty() ? 0.0 : metrics::formation_error(p, offsets, scored_diameter_).error;
  // A swarm with a member not yet heard from is not formed, whatever the others do.
  const bool whole = all_heard && !p.empty();
  if (whole) {
    centroid /= static_cast<double>(p.size());
    flight_.add(t, centroid, e_dist_);
  }
  if (!awaiting_assignment_ && all_heard) {
    recovery_.add(t, e_dist_);
    if (dvs && assignment_) recovery_.add_scale(t, dvs->r, assignment_->r);
  }
  at_goal_ = whole && (centroid - goal_).norm() <= metrics::kGoalTolerance;
  dvs_flew_ = dvs_flew_ || dvs.has_value();
  if (dvs && samples_ % kScaleEvery == 0) scale_.push_back({t, dvs->r, dvs->alpha});
  if (sink_) {
    sink_->safety(t, e_dist_, recorder_.sample_agent_distance(), recorder_.sample_obstacle_clearance());
    if (samples_ % kRecordEvery == 0) {
      for (const auto& [id, d] : drones)
        if (flying_.count(id)) sink_->state(t, id, d.p, d.v);
      if (dvs) sink_->dvs(t, *dvs);
    }
  }
  ++samples_;
  return e_dist_;
}

bool MissionMeter::done(std::size_t events) const {
  if (events_ < events) return false;
  for (const auto& r : recovery_.recoveries())
    if (!metrics::recovered(r, dvs_flew_)) return false;
  return at_goal_ && e_dist_ < metrics::kFormedError;
}

metrics::Summary MissionMeter::summary(double time_limit) const {
  metrics::Summary s;
  s.collisions = recorder_.collisions();
  s.min_obstacle_clearance = recorder_.min_obstacle_clearance();
  s.min_agent_distance = recorder_.min_agent_distance();
  s.t_f = flight_.t_f();
  s.outside_bounds = recorder_.outside_bounds();
  s.recovery = recovery_.recoveries();
  s.refused_events = refused_;
  s.failures =
      metrics::mission_failures(s.collisions, s.outside_bounds, s.recovery, dvs_flew_, flight_.t_goal(), time_limit);
  s.success = s.failures.empty();
  s.e_dist_final = e_dist_;
  s.scale = scale_;
  return s;
}

}  // namespace dg::runner
