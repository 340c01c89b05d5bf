#pragma once
// One drone's planning stack [paper III-D, design.md §4.5, §4.7], the same in dg-agent and the in-process
// runner: its scans build a local map, its replans follow its slot on the DVS clear of obstacles and
// of the other drones' broadcast plans, and on the formation's outline it forwards FoV clouds for the
// swarm map. Transport-free: the caller delivers samples and sends what comes out.
#include <Eigen/Core>

#include <cstdint>
#include <optional>

#include "formation/paas.hpp"
#include "map/cloud_filter.hpp"
#include "map/local_map.hpp"
#include "planner/agent_planner.hpp"
#include "planner/global_path.hpp"
#include "planner/swarm_index.hpp"

namespace dg::planner {

struct AgentParams {
  PlannerParams planner;
  map::LocalMapParams map;
  map::FovParams fov;
  double w_laplacian;  // plan_to_goal only: weight of the SF baseline's formation cost
  // Height of a known flat ground (the mission box's floor), m. [decision] When given, returns
  // within one map cell of it are the ground, not obstacles: they stay out of the local map and of
  // the forwarded clouds, and the distance the planner reads is the smaller of the map's and the
  // height above this plane, as drones keep an altitude floor from their altimeter (the guidance
  // takes the swarm map's floor as a plane the same way). Mapped, the ground put a plane of sites
  // under every window, and ground rays were most of each scan: in open space that was most of the
  // map, EDT and swarm-map work (docs/benchmarks.md). Unset: the ground is mapped.
  std::optional<double> ground_z;
  // Height of the mission box's top, m: plans keep below it as below any obstacle (a drone's
  // geofence). Under gusts, drones with no ceiling climbed out of the box. Unset: no ceiling.
  std::optional<double> ceiling_z;
};

// Whether `mine` comes closer than 2 r_a (downwash metric) to `other`, another drone's newer plan,
// from now on: then the drone must replan at once rather than at its next cycle (as EGO-Swarm does
// on receipt), or a neighbour that brakes is rear-ended. False if either is empty.
bool plans_conflict(const traj::Trajectory& mine, const traj::Trajectory& other, std::int64_t now_ns,
                    const PlannerParams& params);

class Agent {
 public:
  Agent(int id, const AgentParams& params);

  // A scan of its own LiDAR goes into the local map. On the outline the FoV cut along the direction
  // of flight comes back for the swarm map when the rate limiter admits it.
  std::optional<map::Cloud> sense(std::int64_t now_ns, const Eigen::Vector3d& origin, const map::Points& points,
                                  const Eigen::Vector3d& velocity, bool on_outline);

  // One replan of a plan starting at t0_ns, from the state of the plan being flown (`odom` before
  // the first). No DVS or no slot in the assignment: the planner's fallback (fly the last plan,
  // brake). `others` holds the latest plans of every drone still heard from (its own is skipped): a
  // drone that keeps an old plan and hovers at its end is still there.
  PlanResult plan(std::int64_t t0_ns, const State& odom, const formation::Assignment* assignment,
                  const traj::Trajectory* dvs, const SwarmIndex& others);

  // The SF baseline of the gap benchmark (Quan et al., ICRA 2022) instead of the DVS: the same
  // replan toward a fixed point, this drone's target on the global path (GlobalPath::target of its
  // slot offset at the assignment's scale r, seen from the plan's start), with the graph-Laplacian formation cost
  // (planner/laplacian.hpp, weight w_laplacian) against the others' broadcast plans, the desired
  // shape being the assignment's offsets in agent-id order. [decision] A fixed point per replan, not
  // a reference moving at some speed: SF has no time-parameterised reference, and one moving in
  // formation would be a virtual structure. The cost is left out until every member of the
  // assignment has broadcast a plan (it needs them all); no slot for this drone: the planner's
  // fallback, as in plan().
  PlanResult plan_to_goal(std::int64_t t0_ns, const State& odom, const formation::Assignment* assignment,
                          const GlobalPath& path, const SwarmIndex& others);

  // plans_conflict(its current plan, other): see below.
  bool conflicts(std::int64_t now_ns, const traj::Trajectory& other) const;

  // The obstacle distance its plans are optimized and checked against, m (d/dp into *gradient).
  double obstacle_distance(const Eigen::Vector3d& p, Eigen::Vector3d* gradient = nullptr) const;

  int id() const { return id_; }
  const map::LocalMap& local_map() const { return map_; }

 private:
  // What both kinds of replan share: the start state, the others' plans and the own distance field.
  PlanInput common_input(std::int64_t t0_ns, const State& odom, const SwarmIndex& others) const;

  int id_;
  AgentParams params_;
  map::LocalMap map_;
  AgentPlanner planner_;
  map::CloudRateLimiter limiter_;
  map::Points scan_;  // the last scan without its ground returns
};

}  // namespace dg::planner
