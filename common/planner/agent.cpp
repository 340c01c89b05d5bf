#include "planner/agent.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>

#include "planner/laplacian.hpp"

namespace dg::planner {

Agent::Agent(int id, const AgentParams& params)
    : id_(id), params_(params), map_(params.map), planner_(params.planner) {}

std::optional<map::Cloud> Agent::sense(std::int64_t now_ns, const Eigen::Vector3d& origin, const map::Points& points,
                                       const Eigen::Vector3d& velocity, bool on_outline) {
  const map::Points* scan = &points;
  if (params_.ground_z) {
    const float ground = float(*params_.ground_z + params_.map.resolution);
    scan_.clear();
    // A non-finite point stays in, for the map to reject the scan as it rejects any such scan.
    std::copy_if(points.begin(), points.end(), std::back_inserter(scan_),
                 [ground](const auto& p) { return !(p.z() <= ground); });
    scan = &scan_;
  }
  map_.insert(origin, *scan);
  if (!on_outline) return std::nullopt;
  // Hovering has no direction of flight: look along +x, the missions' direction of travel.
  const Eigen::Vector3d dir = velocity.norm() > 0.2 ? velocity : Eigen::Vector3d::UnitX();
  map::Cloud fov{origin, map::select_fov_cloud(*scan, origin, dir, params_.fov)};
  if (fov.points.empty() || !limiter_.admit(now_ns, fov.points.size())) return std::nullopt;
  return fov;
}

PlanInput Agent::common_input(std::int64_t t0_ns, const State& odom, const SwarmIndex& others) const {
  PlanInput input;
  input.t0_ns = t0_ns;
  // Replan from the state of the trajectory being flown, not from noisy odometry.
  const traj::Trajectory& flying = planner_.last();
  if (flying.empty()) {
    input.start = odom;
  } else {
    const double t = flying.local_time(t0_ns);
    input.start = {flying.position(t), flying.velocity(t), flying.acceleration(t)};
  }
  input.others = &others;
  input.self = id_;
  input.distance = [this](const Eigen::Vector3d& p, Eigen::Vector3d* g) { return obstacle_distance(p, g); };
  return input;
}

double Agent::obstacle_distance(const Eigen::Vector3d& p, Eigen::Vector3d* gradient) const {
  // The field's zero level runs through occupied cell centres: the surface may be half a cell nearer.
  const double d = map_.distance(p, gradient) - 0.5 * std::sqrt(3.0) * params_.map.resolution;
  const double floored = params_.ground_z ? map::above_ground(d, p, *params_.ground_z, gradient) : d;
  return params_.ceiling_z ? map::below_ceiling(floored, p, *params_.ceiling_z, gradient) : floored;
}

PlanResult Agent::plan(std::int64_t t0_ns, const State& odom, const formation::Assignment* assignment,
                       const traj::Trajectory* dvs, const SwarmIndex& others) {
  PlanInput input = common_input(t0_ns, odom, others);
  if (assignment && dvs) {
    for (const auto& s : assignment->slots)
      if (s.agent == id_) input.slot = dvs_slot(*dvs, s.offset, assignment->r0);
  }
  return planner_.replan(input);
}

PlanResult Agent::plan_to_goal(std::int64_t t0_ns, const State& odom, const formation::Assignment* assignment,
                               const GlobalPath& path, const SwarmIndex& others) {
  PlanInput input = common_input(t0_ns, odom, others);
  const std::map<int, traj::Trajectory>& trajectories = others.plans();
  if (assignment) {
    std::vector<Eigen::Vector3d> offsets;  // of the members, in id order (assign() sorts the slots so)
    std::vector<traj::Trajectory> others;
    int self = -1;
    bool all_heard = true;
    for (const auto& slot : assignment->slots) {
      if (slot.agent < 0) continue;
      const Eigen::Vector3d offset = formation::slot_world(*assignment, slot, {});  // at the assignment's r
      if (slot.agent == id_) {
        self = static_cast<int>(offsets.size());
        input.slot = [target = path.target(offset, input.start.p)](std::int64_t, double) {
          return Motion{target, Eigen::Vector3d::Zero()};
        };
      } else if (const auto it = trajectories.find(slot.agent); it != trajectories.end() && !it->second.empty()) {
        others.push_back(it->second);
      } else {
        all_heard = false;
      }
      offsets.push_back(offset);
    }
    if (self >= 0 && all_heard && offsets.size() >= 2)
      input.extra.push_back(
          laplacian_formation_term(std::move(others), normalized_laplacian(offsets), self, t0_ns, params_.w_laplacian));
  }
  return planner_.replan(input);
}

bool plans_conflict(const traj::Trajectory& mine, const traj::Trajectory& other, std::int64_t now_ns,
                    const PlannerParams& p) {
  if (mine.empty() || other.empty()) return false;
  return closer_than(mine, now_ns, other, 2.0 * p.r_a, p.downwash, p.check_dt);
}

bool Agent::conflicts(std::int64_t now_ns, const traj::Trajectory& other) const {
  return plans_conflict(planner_.last(), other, now_ns, params_.planner);
}

}  // namespace dg::planner
