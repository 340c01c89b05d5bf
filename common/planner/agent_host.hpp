#pragma once
// The rules of one host of drones, transport-free, so that dg-agent (a host of a few drones) and the
// in-process runner (one host of them all) fly by the same ones: which drones have left or
// rejoined, which joiners are not yet heard from, when another drone's plan is too old to count,
// which scans wait for the next replan, and which drone replans next (planner::ReplanQueue).
//
// The caller hands in every input with the mission time it arrived at, asks next() which drone to
// replan, calls replan() and sends what comes out. Nothing here locks or reads a clock: calls come
// from one thread, except sense() and agent() for different drones, which may run side by side.
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <vector>

#include "formation/paas.hpp"
#include "map/cloud.hpp"
#include "planner/agent.hpp"
#include "planner/replan_queue.hpp"
#include "planner/swarm_index.hpp"

namespace dg::planner {

struct HostParams {
  double rate_hz;        // due replans per drone per mission second
  double lead_s;         // a plan starts this far ahead of its replan: solve, delivery, vehicle
  double dvs_timeout_s;  // a DVS not renewed for this long is lost: fly the plan, then brake
  // A hosted drone whose vehicle has not reported for this long is not replanned: its vehicle is
  // gone (a crash, a dead autopilot link), so its plans stop and dg-paas takes it as gone.
  double vehicle_timeout_s;
  int max_pending_scans;  // per drone; a stalled host drops the oldest beyond this
  // How long a host may be cut off before dg-agent exits to be started again: a hosted drone dg-paas
  // took as gone and did not take back while the host planned it (unheard_by_ground), or no
  // odometry from its own vehicles (deaf).
  double unheard_restart_s;
  // How long a host that has heard nothing at all of the swarm since its start waits before it takes
  // itself as deaf: longer than the rest of the swarm may take to start.
  double silent_start_s;
};

// One replan's outcome, for the caller to send.
struct Replan {
  int id = -1;
  std::int64_t t0_ns = 0;
  PlanResult result;
  std::vector<map::Cloud> clouds;  // FoV cuts of its pending scans, for the swarm map
};

struct HostStats {
  std::uint64_t plans = 0;
  std::uint64_t late_plans = 0;  // solved only after the start they were given
  double latest_s = 0.0;         // the latest of those, mission s past its start
  std::uint64_t scans_dropped = 0;
  // Mission s between a drone's replans. A p99 well past the period means the host fell behind
  // (in emulation, the CPU): every drone then flies its plans longer than the planner assumes.
  std::vector<double> intervals_s;
};

class AgentHost {
 public:
  AgentHost(std::vector<int> ids, AgentParams agent, HostParams params);

  void on_assignment(formation::Assignment assignment);
  void on_dvs(traj::Trajectory dvs, std::int64_t now_ns);
  void on_event(const formation::SwarmEvent& event, std::int64_t now_ns);
  // Any drone's plan as broadcast, a hosted one's echo included.
  void on_trajectory(int id, traj::Trajectory plan, std::int64_t now_ns);
  // stamp_ns: when the vehicle measured it (mission time). Hosted drones only; others are ignored.
  void on_odometry(int id, const State& state, std::int64_t stamp_ns);
  void on_scan(int id, map::Cloud scan);  // hosted drones only; others are ignored

  // Starts a cycle when one is due at now_ns: every hosted drone replans once, in id order. After a
  // stall of the host, none replans for a period.
  void tick(std::int64_t now_ns);
  // Starts a cycle now; the drones in `skipped` miss it and answer no conflict in it (a stalled
  // host, as the runner's stress emulates).
  void start_cycle(const std::set<int>& skipped = {});
  // The hosted drone to replan now, if any: conflicts first, then the cycle's due ones. A drone
  // that has left, or whose vehicle has not reported yet or not for vehicle_timeout_s, is passed
  // over.
  std::optional<int> next(std::int64_t now_ns);

  // Senses the drone's pending scans into its local map; the forwarded cuts come back.
  std::vector<map::Cloud> sense(int id, std::int64_t now_ns);
  // Senses, then replans `id` (from next()) for a start at now_ns + lead_s against the latest plans
  // of the others. solved_ns, the mission time the solve ended, counts late plans. The new plan is
  // this host's view of the drone from now on, and a hosted plan it crosses replans next.
  Replan replan(int id, std::int64_t now_ns);
  // The same with Agent::plan_to_goal on `path` instead of the DVS: the SF baseline.
  Replan replan_to_goal(int id, std::int64_t now_ns, const GlobalPath& path);
  void solved(const Replan& replan, std::int64_t solved_ns);

  // The plans a replan flies against: every drone's latest heard, however old (its vehicle holds
  // the plan's end: a drone whose host stalled 3 s, dropped after 1 s, was rammed where it hovered,
  // 0.30 m), the hosted drones' own latest, and the joiners not yet heard from, at rest where they
  // joined. Only a LEAVE on command takes a drone out. A hosted
  // joiner whose vehicle reports is not held so: this cycle plans it, one after the other as any
  // drone (held at rest instead, every drone of the runner's first cycle planned around statues:
  // heart20 t_f +0.4 s, pentagram80 +0.8 s, docs/decisions.md D42). Kept indexed as they change
  // (planner::SwarmIndex), so that a replan and a conflict check look only at the drones in reach.
  const std::map<int, traj::Trajectory>& others() const { return index_.plans(); }

  const Agent& agent(int id) const { return drones_.at(id).agent; }
  // The hosted drones' latest plans: what this host has sent.
  const std::map<int, traj::Trajectory>& published() const { return published_; }
  HostStats stats() const;
  const std::vector<int>& ids() const { return ids_; }
  // The hosted drones dg-paas took as gone for their silence and did not take back though this host
  // has planned each of them for unheard_restart_s since, and still does: its plans do not reach
  // the ground. A secured host whose key exchange with dg-paas never completed is such a one (Fast DDS
  // 2.9.1, docs/security.md); a new participant pairs up afresh, so dg-agent exits to be restarted.
  std::vector<int> unheard_by_ground(std::int64_t now_ns) const;
  // How many vehicles' odometry writers the host is matched with, as DDS says, at now_ns; the
  // first call is the host's start.
  void on_vehicle_writers(int matched, std::int64_t now_ns);
  // The host hears nothing of its own vehicles (the same unfinished key exchange, with its dg-sim or
  // its PX4 bridge), or nothing at all: for unheard_restart_s, no odometry while a hosted drone has
  // joined (since its JOIN, and while matched with a vehicle once one reported); for silent_start_s,
  // nothing of the swarm since the start. A vehicle that reported and is gone (unmatched), a joiner
  // whose JOIN has not come yet (an emulated vehicle reports from its JOIN on) and a drone that left
  // are no such sign.
  bool deaf(std::int64_t now_ns) const;

 private:
  struct Drone {
    Agent agent;
    std::optional<State> odom;  // what the vehicle reports
    std::int64_t odom_ns = 0;   // and when it measured it
    std::vector<map::Cloud> scans;
    std::optional<std::int64_t> last_t0;
    std::uint64_t scans_dropped = 0;  // per drone, as sense() may run side by side
  };

  bool hosted(int id) const { return drones_.count(id) > 0; }
  // Puts id's plan as others() holds it into the index, after any of heard_, published_, unheard_ or
  // its odometry changed.
  void refresh(int id);
  // The hosted drones but `id` whose published plan comes closer than 2 r_a to `plan` (id's, newer)
  // from now_ns on (plans_conflict), in id order.
  std::vector<int> crossed(int id, const traj::Trajectory& plan, std::int64_t now_ns) const;
  template <class Plan>
  Replan replan_with(int id, std::int64_t now_ns, Plan&& plan);

  std::vector<int> ids_;
  AgentParams agent_params_;
  HostParams params_;
  std::map<int, Drone> drones_;
  ReplanQueue queue_;
  std::optional<std::int64_t> next_cycle_ns_;
  // A host that stalled (stopped, starved of CPU) for two periods between ticks replans no drone for
  // one more: the plans that came meanwhile are still on their way in, and a replan at once answered
  // where the others had been 3 s before (0.18 m).
  std::optional<std::int64_t> last_tick_ns_;
  std::int64_t settle_until_ns_ = 0;

  std::optional<formation::Assignment> assignment_;
  std::set<int> outline_;  // of assignment_
  std::optional<traj::Trajectory> dvs_;
  std::int64_t dvs_received_ns_ = 0;
  std::map<int, traj::Trajectory> heard_;  // every drone's latest broadcast plan
  std::map<int, traj::Trajectory> published_;
  // Drones that joined and have not been heard from since, as a plan at rest where they joined:
  // their vehicles hover until a first plan comes. Without them a drone flew into a neighbour whose
  // host started a second late (heart20 over 5g-busy: 0.30 m).
  std::map<int, traj::Trajectory> unheard_;
  // Drones that left on command (a LEAVE after their last JOIN, not one dg-paas inferred from their
  // silence): they are gone, so their plans are no obstacle to anyone, and a hosted one plans no
  // more. A leaver's plan kept as an obstacle had the others fly around a ghost. A drone taken as
  // gone for its silence may still fly: its last plan counts (a stalled host under 5g-busy was
  // taken as gone and resumed).
  std::set<int> left_;
  // Hosted drones dg-paas inferred gone and did not take back: the start of the first plan this host
  // made for each since (none yet while it stalls).
  std::map<int, std::optional<std::int64_t>> unheard_planned_since_;
  std::optional<std::int64_t> started_ns_;           // the first on_vehicle_writers
  bool heard_swarm_ = false;                         // an event, assignment, DVS or plan has arrived
  std::set<int> joined_;                             // hosted drones joined and not left on command
  std::optional<std::int64_t> joined_ns_;            // since when joined_ is not empty
  std::optional<std::int64_t> vehicles_matched_ns_;  // since when a vehicle's odometry writer is matched
  std::optional<std::int64_t> odometry_ns_;          // the latest odometry arrival of any hosted drone
  SwarmIndex index_;                                 // of others()
  HostStats stats_;
};

}  // namespace dg::planner
