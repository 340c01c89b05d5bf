#include "agent/agent_node.hpp"

#include <spdlog/spdlog.h>

#include <map>
#include <mutex>
#include <optional>
#include <set>

#include "AgentTrajectory.h"
#include "DvsTrajectory.h"
#include "FormationAssignment.h"
#include "Odometry.h"
#include "PointCloud.h"
#include "dds/node.hpp"
#include "formation/outline.hpp"
#include "msgs/convert.hpp"
#include "util/process.hpp"

namespace dg::agent {

namespace {

struct Drone {
  int id;
  map::LocalMap map;
  planner::AgentPlanner planner;
  map::CloudRateLimiter limiter;
  std::optional<planner::State> odom;  // what the vehicle reports
  std::optional<msgs::Cloud> scan;     // latest, not yet inserted
  std::unique_ptr<dds::Writer<msg::AgentTrajectory>> out;
};

struct Inbox {
  std::mutex mutex;
  std::optional<formation::Assignment> assignment;
  std::optional<traj::Trajectory> dvs;
  std::int64_t dvs_received_ns = 0;
  std::map<int, traj::Trajectory> trajectories;  // every drone's latest, ours included
  std::map<int, planner::State> odom;
  std::map<int, msgs::Cloud> scans;
};

// Offset p_ic of this drone's slot, if it has one.
std::optional<Eigen::Vector3d> slot_offset(const formation::Assignment& a, int id) {
  for (const auto& s : a.slots)
    if (s.agent == id) return s.offset;
  return std::nullopt;
}

}  // namespace

int run(const Options& options) {
  dds::Participant node(dds::NodeOptions("dg-agent", options.ids.front()));
  Inbox in;
  std::set<int> hosted(options.ids.begin(), options.ids.end());
  std::vector<Drone> drones;
  for (int id : options.ids)
    drones.push_back({id, map::LocalMap(options.map), planner::AgentPlanner(options.planner), map::CloudRateLimiter(),
                      std::nullopt, std::nullopt, node.writer<msg::AgentTrajectory>(dds::Topic::AgentTrajectory, id)});
  auto clouds = node.writer<msg::PointCloud>(dds::Topic::SwarmCloud);
  auto assignments = node.reader<msg::FormationAssignment>(dds::Topic::FormationAssignment,
                                                           [&](const msg::FormationAssignment& m) {
                                                             std::lock_guard<std::mutex> lock(in.mutex);
                                                             in.assignment = msgs::from_msg(m);
                                                           });
  auto dvs = node.reader<msg::DvsTrajectory>(dds::Topic::Dvs, [&](const msg::DvsTrajectory& m) {
    std::lock_guard<std::mutex> lock(in.mutex);
    in.dvs = msgs::from_msg(m);
    in.dvs_received_ns = node.clock().now_ns();
  });
  auto trajectories = node.reader<msg::AgentTrajectory>(dds::Topic::AgentTrajectory, [&](const msg::AgentTrajectory& m) {
    std::lock_guard<std::mutex> lock(in.mutex);
    in.trajectories.insert_or_assign(m.agent(), msgs::from_msg(m));
  });
  auto odom = node.reader<msg::Odometry>(dds::Topic::Odometry, [&](const msg::Odometry& m) {
    if (!hosted.count(m.agent())) return;
    std::lock_guard<std::mutex> lock(in.mutex);
    in.odom[m.agent()] = {msgs::from_vec3(m.position()), msgs::from_vec3(m.velocity()), msgs::from_vec3(m.acceleration())};
  });
  auto scans = node.reader<msg::PointCloud>(dds::Topic::Scan, [&](const msg::PointCloud& m) {
    if (!hosted.count(m.agent())) return;
    auto cloud = msgs::from_msg(m);
    std::lock_guard<std::mutex> lock(in.mutex);
    in.scans[m.agent()] = std::move(cloud);
  });
  spdlog::info("hosting {} drone(s) from id {} on domain {} ({})", drones.size(), options.ids.front(), node.domain(),
               node.profile());

  const auto period = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(1.0 / options.rate_hz));
  while (util::sleep_while_running(period)) {
    const std::int64_t now = node.clock().now_ns();
    const std::int64_t t0 = now + static_cast<std::int64_t>(1e9 * options.lead_s);
    std::optional<formation::Assignment> assignment;
    std::optional<traj::Trajectory> dvs_now;
    std::map<int, traj::Trajectory> others;
    {
      std::lock_guard<std::mutex> lock(in.mutex);
      assignment = in.assignment;
      if (in.dvs && now - in.dvs_received_ns < static_cast<std::int64_t>(1e9 * options.dvs_timeout_s)) dvs_now = in.dvs;
      others = in.trajectories;
      for (auto& d : drones) {
        if (auto it = in.odom.find(d.id); it != in.odom.end()) d.odom = it->second;
        if (auto it = in.scans.find(d.id); it != in.scans.end()) d.scan = std::move(it->second), in.scans.erase(it);
      }
    }
    const std::set<int> outline = assignment ? formation::outline_agents(*assignment) : std::set<int>{};
    for (auto& d : drones) {
      if (!d.odom) continue;  // the vehicle has not reported yet: it has not joined
      if (d.scan) {
        d.map.insert(d.scan->origin, d.scan->points);
        const Eigen::Vector3d dir = d.odom->v.norm() > 0.2 ? d.odom->v : Eigen::Vector3d::UnitX();
        if (outline.count(d.id)) {
          msgs::Cloud fov{d.scan->origin, map::select_fov_cloud(d.scan->points, d.scan->origin, dir, options.fov)};
          if (!fov.points.empty() && d.limiter.admit(now, fov.points.size())) {
            msg::PointCloud m;
            msgs::to_msg(d.id, fov, m);
            clouds->write(m);
          }
        }
        d.scan.reset();
      }
      planner::PlanInput input;
      input.t0_ns = t0;
      // Replan from the state of the trajectory being flown, not from noisy odometry.
      const traj::Trajectory& flying = d.planner.last();
      if (flying.empty()) {
        input.start = *d.odom;
      } else {
        const double t = flying.local_time(t0);
        input.start = {flying.position(t), flying.velocity(t), flying.acceleration(t)};
      }
      const auto offset = assignment ? slot_offset(*assignment, d.id) : std::nullopt;
      if (dvs_now && offset) input.slot = planner::dvs_slot(*dvs_now, *offset, assignment->r0);
      for (const auto& [id, t] : others)
        if (id != d.id && t.local_time(now) < t.duration() + options.stale_others_s) input.others.push_back(t);
      // The field's zero level runs through occupied cell centres: the surface may be half a cell nearer.
      const double blur = 0.5 * std::sqrt(3.0) * options.map.resolution;
      input.distance = [&d, blur](const Eigen::Vector3d& p, Eigen::Vector3d* g) { return d.map.distance(p, g) - blur; };
      const auto result = d.planner.replan(input);
      if (result.status != planner::PlanStatus::Ok)
        spdlog::debug("agent {}: {}", d.id, planner::to_string(result.status));
      msg::AgentTrajectory m;
      msgs::to_msg(result.trajectory, d.id, m);
      d.out->write(m);
    }
  }
  spdlog::info("dropped invalid samples: assignments {}, dvs {}, trajectories {}, odometry {}, scans {}",
               assignments->dropped(), dvs->dropped(), trajectories->dropped(), odom->dropped(), scans->dropped());
  return 0;
}

}  // namespace dg::agent
