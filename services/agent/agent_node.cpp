#include "agent/agent_node.hpp"

#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <map>
#include <memory>
#include <string>

#include "AgentTrajectory.h"
#include "DvsTrajectory.h"
#include "FormationAssignment.h"
#include "Odometry.h"
#include "PointCloud.h"
#include "SwarmEvent.h"
#include "dds/node.hpp"
#include "msgs/convert.hpp"
#include "util/inbox.hpp"
#include "util/percentile.hpp"
#include "util/peer_watch.hpp"
#include "util/process.hpp"

namespace dg::agent_node {

namespace {

void log_intervals(std::vector<double> intervals, double period_s) {
  if (intervals.empty()) return;
  std::sort(intervals.begin(), intervals.end());
  const double p99 = util::nearest_rank(intervals, 0.99);
  const bool behind = p99 > 2.0 * period_s;
  spdlog::log(behind ? spdlog::level::warn : spdlog::level::info,
              "replan interval per drone, mission time: median {:.2f} s, p99 {:.2f} s, max {:.2f} s{}",
              util::nearest_rank(intervals, 0.5), p99, intervals.back(),
              behind ? ": the host fell behind its period (a lower --time-scale or fewer drones per host)" : "");
}

}  // namespace

int run(const Options& options) {
  dds::Participant node(dds::NodeOptions("dg-agent", options.ids.front()));
  const auto now = [&] { return node.clock().now_ns(); };
  planner::AgentHost host(options.ids, options.agent, options.host);
  util::Inbox<planner::AgentHost> in;
  std::map<int, std::unique_ptr<dds::Writer<msg::AgentTrajectory>>> out;
  for (int id : options.ids) out[id] = node.writer(dds::topic::AgentTrajectory, id);
  auto clouds = node.writer(dds::topic::SwarmCloud);

  auto assignments = node.reader(dds::topic::FormationAssignment, [&](const msg::FormationAssignment& m) {
    in.push([a = msgs::from_msg(m)](planner::AgentHost& h) mutable { h.on_assignment(std::move(a)); });
  });
  auto dvs = node.reader(dds::topic::Dvs, [&](const msg::DvsTrajectory& m) {
    in.push([t = msgs::from_msg(m), at = now()](planner::AgentHost& h) mutable { h.on_dvs(std::move(t), at); });
  });
  auto events = node.reader(dds::topic::SwarmEvent, [&](const msg::SwarmEvent& m) {
    in.push([e = msgs::from_msg(m), at = now()](planner::AgentHost& h) { h.on_event(e, at); });
  });
  auto trajectories = node.reader(dds::topic::AgentTrajectory, [&](const msg::AgentTrajectory& m) {
    in.push([id = static_cast<int>(m.agent()), t = msgs::from_msg(m), at = now()](planner::AgentHost& h) mutable {
      h.on_trajectory(id, std::move(t), at);
    });
  });
  auto odom = node.reader(
      dds::topic::Odometry,
      [&](const msg::Odometry& m) {
        const planner::State s{msgs::from_vec3(m.position()), msgs::from_vec3(m.velocity()),
                               msgs::from_vec3(m.acceleration())};
        in.push([id = static_cast<int>(m.agent()), s, stamp = m.header().stamp_ns()](planner::AgentHost& h) {
          h.on_odometry(id, s, stamp);
        });
      },
      options.ids);
  auto scans = node.reader(
      dds::topic::Scan,
      [&](const msg::PointCloud& m) {
        in.push([id = static_cast<int>(m.agent()), c = msgs::from_msg(m)](planner::AgentHost& h) mutable {
          h.on_scan(id, std::move(c));
        });
      },
      options.ids);
  spdlog::info("hosting {} drone(s) from id {} on domain {} ({})", options.ids.size(), options.ids.front(),
               node.domain(), node.profile());

  // The host's drones replan one at a time, each from a start taken just before its own replan and
  // against what arrived up to then: with one start for all, the last drones' plans started in the
  // past, and dg-sim jumped into them (a brake from 2 m/s became a dead stop).
  int code = 0;
  // The plans it hears (its own among them) say the swarm is up; then a dg-paas or dg-guidance
  // never heard and not even matched is a pairing that never completed.
  util::PeerWatch paas(options.host.unheard_restart_s), guidance(options.host.unheard_restart_s);
  while (util::sleep_while_running(std::chrono::milliseconds(10))) {
    in.drain(host);
    host.on_vehicle_writers(static_cast<int>(odom->matched_writers()), now());
    const bool planning = trajectories->accepted() > 0;
    paas.update(now(), planning, static_cast<int>(assignments->matched_writers()), assignments->accepted() > 0);
    guidance.update(now(), planning, static_cast<int>(dvs->matched_writers()), dvs->accepted() > 0);
    std::string cut_off;
    if (const std::vector<int> unheard = host.unheard_by_ground(now()); !unheard.empty())
      cut_off = fmt::format("drone(s) {}: dg-paas has not heard this host", fmt::join(unheard, ", "));
    else if (host.deaf(now()))
      cut_off = "no odometry from this host's vehicles";
    else if (paas.cut_off(now()))
      cut_off = "no assignment and no dg-paas matched";
    else if (guidance.cut_off(now()))
      cut_off = "no DVS and no dg-guidance matched";
    if (!cut_off.empty()) {
      spdlog::error("{} for {} s; exiting to be started again", cut_off, options.host.unheard_restart_s);
      code = util::kExitUnheard;
      break;
    }
    host.tick(now());
    for (std::optional<int> id; (id = host.next(now())); in.drain(host)) {
      const planner::Replan r = host.replan(*id, now());
      host.solved(r, now());
      for (const map::Cloud& fov : r.clouds) {
        msg::PointCloud m;
        msgs::to_msg(*id, fov, m);
        clouds->write(m);
      }
      if (r.result.status != planner::PlanStatus::Ok) {
        const planner::Clearance& c = r.result.candidate;
        spdlog::debug("agent {}: {} (candidate: obstacle {:.3f} m, agents {:.3f} m, {:.2f} m/s, {:.1f} m/s^2)", *id,
                      planner::to_string(r.result.status), c.obstacle, c.agents, c.speed, c.accel);
      }
      msg::AgentTrajectory m;
      msgs::to_msg(r.result.trajectory, *id, m);
      out.at(*id)->write(m);
    }
  }
  const planner::HostStats& s = host.stats();
  spdlog::info(
      "{} plans, {} solved after their start (up to {:.3f} s of mission time late; lead {} s); {} scans "
      "dropped unmapped behind a stall",
      s.plans, s.late_plans, s.latest_s, options.host.lead_s, s.scans_dropped);
  log_intervals(s.intervals_s, 1.0 / options.host.rate_hz);
  spdlog::info("dropped invalid samples: assignments {}, dvs {}, trajectories {}, odometry {}, scans {}, events {}",
               assignments->dropped(), dvs->dropped(), trajectories->dropped(), odom->dropped(), scans->dropped(),
               events->dropped());
  return code;
}

}  // namespace dg::agent_node
