#include "agent/agent_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <map>
#include <mutex>
#include <optional>
#include <set>

#include "AgentTrajectory.h"
#include "DvsTrajectory.h"
#include "FormationAssignment.h"
#include "Odometry.h"
#include "PointCloud.h"
#include "SwarmEvent.h"
#include "dds/node.hpp"
#include "formation/outline.hpp"
#include "metrics/metrics.hpp"
#include "msgs/convert.hpp"
#include "planner/replan_queue.hpp"
#include "planner/safety.hpp"
#include "util/process.hpp"

namespace dg::agent_node {

namespace {

struct Drone {
  planner::Agent agent;
  std::optional<planner::State> odom;  // what the vehicle reports
  std::vector<msgs::Cloud> scans;      // received since the last replan, oldest first
  std::unique_ptr<dds::Writer<msg::AgentTrajectory>> out;
  std::optional<std::int64_t> last_t0;  // of its last replan, mission ns
};

struct Inbox {
  std::mutex mutex;
  std::optional<formation::Assignment> assignment;
  std::optional<traj::Trajectory> dvs;
  std::int64_t dvs_received_ns = 0;
  std::map<int, traj::Trajectory> trajectories;  // every drone's latest, ours included
  std::map<int, std::int64_t> heard_ns;          // when each last arrived
  std::map<int, traj::Trajectory> published;     // the hosted drones' last plans
  std::set<int> conflicted;                      // hosted drones whose plan a newer one crosses
  std::map<int, planner::State> odom;
  // Drones that joined and have not been heard from since, as a plan at rest where they joined:
  // their vehicles hover until a first plan comes. Without them a drone flew into a neighbour whose
  // host started a second late (heart20 over 5g-busy: 0.30 m, drones 12 and 17 at 1.7 s).
  std::map<int, traj::Trajectory> unheard;
  // Every scan goes into the local map, as in process: the LiDAR runs at 10 Hz and the replans at 5,
  // and keeping only the latest left the maps half the scans. Bounded: a stalled host drops the oldest.
  static constexpr std::size_t kMaxPendingScans = 10;
  std::map<int, std::vector<msgs::Cloud>> scans;
  std::uint64_t scans_dropped = 0;
  // Drones that left on command (a LEAVE after their last JOIN, not one dg-paas inferred from their
  // silence): as in the in-process runner they are gone, so their plans are no obstacle to anyone,
  // and a hosted one plans no more. Before, a leaver's host went on publishing its last plan and
  // the others flew around that ghost (heart20's leave recoveries took 2-15 s multi-process against
  // 1-1.7 s in process, and drones got stuck). A drone taken as gone for its silence may still fly:
  // its plans count while they come (a stalled host under 5g-busy was taken as gone and resumed).
  std::set<int> left;
  std::set<int> rejoined;  // hosted drones back after a LEAVE: they start afresh
};

}  // namespace

int run(const Options& options) {
  dds::Participant node(dds::NodeOptions("dg-agent", options.ids.front()));
  Inbox in;
  std::set<int> hosted(options.ids.begin(), options.ids.end());
  std::vector<Drone> drones;
  for (int id : options.ids)
    drones.push_back({planner::Agent(id, options.agent), std::nullopt, {},
                      node.writer(dds::topic::AgentTrajectory, id), std::nullopt});
  auto clouds = node.writer(dds::topic::SwarmCloud);
  auto assignments = node.reader(dds::topic::FormationAssignment,
                                                           [&](const msg::FormationAssignment& m) {
                                                             std::lock_guard<std::mutex> lock(in.mutex);
                                                             in.assignment = msgs::from_msg(m);
                                                           });
  auto dvs = node.reader(dds::topic::Dvs, [&](const msg::DvsTrajectory& m) {
    std::lock_guard<std::mutex> lock(in.mutex);
    in.dvs = msgs::from_msg(m);
    in.dvs_received_ns = node.clock().now_ns();
  });
  auto events = node.reader(dds::topic::SwarmEvent, [&](const msg::SwarmEvent& m) {
    std::lock_guard<std::mutex> lock(in.mutex);
    for (std::size_t i = 0; i < m.agents().size(); ++i) {
      const int id = m.agents()[i];
      if (m.kind() == msg::JOIN) {
        if (in.left.erase(id) && hosted.count(id)) in.rejoined.insert(id);
        if (!in.trajectories.count(id))  // a brake from rest: held from now on (a_max is moot)
          in.unheard[id] = planner::brake_trajectory({msgs::from_vec3(m.positions()[i]), Eigen::Vector3d::Zero(),
                                                      Eigen::Vector3d::Zero()}, 1.0, node.clock().now_ns());
        continue;
      }
      if (m.reason().to_string() == msgs::kReasonPlannerLost) continue;
      in.left.insert(id);
      in.trajectories.erase(id);
      in.heard_ns.erase(id);
      in.published.erase(id);
      in.odom.erase(id);
      in.scans.erase(id);
      in.unheard.erase(id);
    }
  });
  auto trajectories = node.reader(dds::topic::AgentTrajectory, [&](const msg::AgentTrajectory& m) {
    auto plan = msgs::from_msg(m);
    const std::int64_t now = node.clock().now_ns();
    std::lock_guard<std::mutex> lock(in.mutex);
    if (in.left.count(m.agent())) return;  // still in flight when its LEAVE came
    if (!hosted.count(m.agent()))
      for (const auto& [id, mine] : in.published)
        if (planner::plans_conflict(mine, plan, now, options.agent.planner)) in.conflicted.insert(id);
    in.trajectories.insert_or_assign(m.agent(), std::move(plan));
    in.heard_ns[m.agent()] = now;
    in.unheard.erase(m.agent());
  });
  auto odom = node.reader(dds::topic::Odometry, [&](const msg::Odometry& m) {
    std::lock_guard<std::mutex> lock(in.mutex);
    if (in.left.count(m.agent())) return;  // a rejoin starts from the vehicle's new odometry
    in.odom[m.agent()] = {msgs::from_vec3(m.position()), msgs::from_vec3(m.velocity()), msgs::from_vec3(m.acceleration())};
  }, options.ids);
  auto scans = node.reader(dds::topic::Scan, [&](const msg::PointCloud& m) {
    auto cloud = msgs::from_msg(m);
    std::lock_guard<std::mutex> lock(in.mutex);
    if (in.left.count(m.agent())) return;
    auto& pending = in.scans[m.agent()];
    if (pending.size() == Inbox::kMaxPendingScans) pending.erase(pending.begin()), ++in.scans_dropped;
    pending.push_back(std::move(cloud));
  }, options.ids);
  spdlog::info("hosting {} drone(s) from id {} on domain {} ({})", drones.size(), options.ids.front(), node.domain(),
               node.profile());

  // Every period all hosted drones replan, one at a time, each against the newest plans and from a
  // start time taken just before its own replan: with one time for all, the last drones' plans
  // started in the past, and dg-sim jumped into them (a brake from 2 m/s became a dead stop).
  // In between, within 10 ms, and ahead of the rest of the cycle, the drones whose plan a newer
  // plan crosses, from another process or from a drone hosted here (planner::ReplanQueue).
  const auto period = static_cast<std::int64_t>(1e9 / options.rate_hz);
  std::int64_t next_cycle = node.clock().now_ns() + period;
  planner::ReplanQueue queue;
  std::map<int, Drone*> by_id;
  for (auto& d : drones) by_id[d.agent.id()] = &d;
  std::optional<std::uint64_t> outline_seq;  // the assignment `outline` was computed for
  std::set<int> outline;
  std::uint64_t plans = 0, late_plans = 0;  // late: solved only after the start it was given
  // Mission time between a drone's replans. Its p99 well past the period means the host fell behind
  // (in emulation, the CPU): every drone then flies its plans longer than the planner assumes.
  std::vector<double> intervals;  // s
  double latest_s = 0;
  while (util::sleep_while_running(std::chrono::milliseconds(10))) {
    if (const std::int64_t now = node.clock().now_ns(); now >= next_cycle) {
      next_cycle = std::max(next_cycle + period, now);
      queue.start_cycle(options.ids);
    }
    for (;;) {
      std::optional<formation::Assignment> assignment;
      std::optional<traj::Trajectory> dvs_now;
      std::map<int, traj::Trajectory> others;
      std::optional<int> next;
      std::int64_t now = 0;
      {
        std::lock_guard<std::mutex> lock(in.mutex);
        for (int id : in.conflicted) queue.conflict(id);
        in.conflicted.clear();
        if (!(next = queue.next())) break;
        now = node.clock().now_ns();
        Drone& d = *by_id.at(*next);
        if (in.rejoined.erase(*next)) d = Drone{planner::Agent(*next, options.agent), std::nullopt, {}, std::move(d.out), std::nullopt};
        if (in.left.count(*next)) continue;
        if (auto it = in.odom.find(*next); it != in.odom.end()) d.odom = it->second;
        if (!d.odom) continue;  // the vehicle has not reported yet: it has not joined
        if (auto it = in.scans.find(*next); it != in.scans.end()) d.scans = std::move(it->second), in.scans.erase(it);
        assignment = in.assignment;
        if (in.dvs && now - in.dvs_received_ns < static_cast<std::int64_t>(1e9 * options.dvs_timeout_s)) dvs_now = in.dvs;
        for (const auto& [id, t] : in.trajectories)
          if (now - in.heard_ns[id] < static_cast<std::int64_t>(1e9 * options.stale_others_s)) others.emplace(id, t);
        for (const auto& [id, t] : in.published) others.insert_or_assign(id, t);  // newer than their echo
        for (const auto& [id, t] : in.unheard) others.emplace(id, t);  // a plan heard comes first
      }
      Drone& d = *by_id.at(*next);
      const int id = *next;
      if (assignment && assignment->seq != outline_seq) {
        outline = formation::outline_agents(*assignment);
        outline_seq = assignment->seq;
      }
      const bool on_outline = assignment && outline.count(id) > 0;
      for (const msgs::Cloud& scan : d.scans)
        if (const auto fov = d.agent.sense(now, scan.origin, scan.points, d.odom->v, on_outline)) {
          msg::PointCloud m;
          msgs::to_msg(id, msgs::Cloud{fov->origin, fov->points}, m);
          clouds->write(m);
        }
      d.scans.clear();
      const std::int64_t t0 = node.clock().now_ns() + static_cast<std::int64_t>(1e9 * options.lead_s);
      const auto result = d.agent.plan(t0, *d.odom, assignment ? &*assignment : nullptr,
                                       dvs_now ? &*dvs_now : nullptr, others);
      ++plans;
      if (d.last_t0) intervals.push_back(1e-9 * static_cast<double>(t0 - *d.last_t0));
      d.last_t0 = t0;
      if (const std::int64_t solved = node.clock().now_ns(); solved > t0) {
        ++late_plans;
        latest_s = std::max(latest_s, 1e-9 * static_cast<double>(solved - t0));
      }
      if (result.status != planner::PlanStatus::Ok) {
        const planner::Clearance& c = result.candidate;
        spdlog::debug("agent {}: {} ({}; candidate: obstacle {:.3f} m, agents {:.3f} m, {:.2f} m/s, {:.1f} m/s^2)", id,
                      planner::to_string(result.status), dvs_now ? "DVS" : "no DVS", c.obstacle, c.agents, c.speed, c.accel);
      }
      {
        std::lock_guard<std::mutex> lock(in.mutex);
        in.published[id] = result.trajectory;
        for (const auto& [other, mine] : in.published)
          if (other != id && planner::plans_conflict(mine, result.trajectory, t0, options.agent.planner))
            queue.conflict(other);
      }
      msg::AgentTrajectory m;
      msgs::to_msg(result.trajectory, id, m);
      d.out->write(m);
    }
  }
  spdlog::info("{} plans, {} solved after their start (up to {:.3f} s of mission time late; --lead {} s); {} scans "
               "dropped unmapped behind a stall", plans, late_plans, latest_s, options.lead_s, in.scans_dropped);
  if (!intervals.empty()) {
    std::sort(intervals.begin(), intervals.end());
    const double p99 = metrics::nearest_rank(intervals, 0.99);
    const bool behind = p99 > 2e-9 * static_cast<double>(period);
    spdlog::log(behind ? spdlog::level::warn : spdlog::level::info,
                "replan interval per drone, mission time: median {:.2f} s, p99 {:.2f} s, max {:.2f} s{}",
                metrics::nearest_rank(intervals, 0.5), p99, intervals.back(),
                behind ? ": the host fell behind its period (a lower --time-scale or fewer drones per host)" : "");
  }
  spdlog::info("dropped invalid samples: assignments {}, dvs {}, trajectories {}, odometry {}, scans {}, events {}",
               assignments->dropped(), dvs->dropped(), trajectories->dropped(), odom->dropped(), scans->dropped(),
               events->dropped());
  return 0;
}

}  // namespace dg::agent_node
