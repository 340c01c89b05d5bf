#include "px4/px4_node.hpp"

#include <spdlog/spdlog.h>

#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "AgentTrajectory.h"
#include "Odometry.h"
#include "SwarmEvent.h"
#include "dds/node.hpp"
#include "formation/paas.hpp"
#include "msgs/convert.hpp"
#include "px4/bridge.hpp"
#include "px4/frames.hpp"
#include "px4/link.hpp"
#include "util/inbox.hpp"
#include "util/percentile.hpp"
#include "util/process.hpp"

namespace dg::px4_node {

namespace {

namespace S = px4_msgs::msg::VehicleStatus_Constants;

int system_id_of(const Options& o, int id) { return o.system_id > 0 ? o.system_id : id + 1; }

// One drone's bridge and its endpoints; the inbox is drained by the main loop, which alone touches
// the bridge and writes.
struct Drone {
  Drone(int id, const Options& o) : bridge(o.params, system_id_of(o, id), o.on_leave) {}
  px4::Bridge bridge;
  util::Inbox<px4::Bridge> in;
  std::unique_ptr<px4_link::Link> link;
  std::unique_ptr<dds::Writer<msg::Odometry>> odom;
  px4::Bridge::Phase logged = px4::Bridge::Phase::Waiting;
};

}  // namespace

int run(const Options& options) {
  if (options.ids.size() > 1 && options.system_id > 0)
    throw std::invalid_argument("--system-id names one vehicle: give it with --id");
  // It speaks for its drones on dg/agent/odom, each writer with its drone's id.
  dds::Participant node(dds::NodeOptions("dg-px4", options.ids.front()));
  const auto now = [&] { return node.clock().now_ns(); };
  std::map<int, Drone> drones;
  for (const int id : options.ids) {
    Drone& d = drones.try_emplace(id, id, options).first->second;
    px4_link::Handlers h;
    h.odometry = [&d, id, now](const px4_msgs::msg::VehicleOdometry& m) {
      d.in.push([&d, id, pose = px4::to_world(m), published = m.timestamp(), at = now()](px4::Bridge& b) {
        const px4::DroneState s = b.on_odometry(pose, published, at);
        msg::Odometry out;
        out.agent(id);
        out.position(msgs::to_vec3(s.p));
        out.velocity(msgs::to_vec3(s.v));
        out.acceleration(msgs::to_vec3(s.a));
        out.yaw(s.yaw);
        d.odom->write(out, s.stamp_ns);
      });
    };
    h.status = [&d, now](const px4_msgs::msg::VehicleStatus& m) {
      d.in.push([m, at = now()](px4::Bridge& b) { b.on_status(m, at); });
    };
    d.odom = node.writer(dds::topic::Odometry, id);
    d.link = std::make_unique<px4_link::Link>(node, px4::px4_namespace(options.ns_pattern, id),
                                              px4_link::Side::Companion, std::move(h));
    spdlog::info("drone {}: PX4 system {} on rt/{}/fmu/...", id, system_id_of(options, id),
                 px4::px4_namespace(options.ns_pattern, id));
  }
  auto plans = node.reader(
      dds::topic::AgentTrajectory,
      [&](const msg::AgentTrajectory& m) {
        const auto it = drones.find(m.agent());
        if (it == drones.end()) return;
        it->second.in.push(
            [t = msgs::from_msg(m), at = now()](px4::Bridge& b) mutable { b.on_plan(std::move(t), at); });
      },
      options.ids);
  // A LEAVE dg-paas inferred from the planner's silence is not taken: the drone holds on its own
  // rule, and flies again if its agent comes back. Its own LEAVE comes back too, when it has left.
  auto events = node.reader(dds::topic::SwarmEvent, [&](const msg::SwarmEvent& m) {
    const formation::SwarmEvent e = msgs::from_msg(m);
    if (e.kind != formation::SwarmEvent::Kind::Leave || formation::inferred_leave(e)) return;
    for (const int id : e.agents)
      if (const auto it = drones.find(id); it != drones.end())
        it->second.in.push([](px4::Bridge& b) { b.on_swarm_leave(); });
  });
  auto events_out = node.writer(dds::topic::SwarmEvent);

  // Ticks on a grid of the rate in mission time (wall time at the mission's scale), so a late tick
  // does not shift the next ones.
  const std::int64_t period_ns = util::to_ns(1.0 / options.rate_hz);
  std::int64_t next_ns = now();
  while (util::running()) {
    next_ns += period_ns;
    const std::int64_t wait = node.clock().to_wall_ns(next_ns - now());
    if (wait > 0 && !util::sleep_while_running(std::chrono::nanoseconds(wait))) break;
    const std::int64_t t = now();
    if (t > next_ns + period_ns) next_ns = t;  // stalled for a period or more: no burst to catch up
    for (auto& [id, d] : drones) {
      d.in.drain(d.bridge);
      const bool was_holding = d.bridge.holding();
      const px4::BridgeOutput out = d.bridge.tick(t);
      // Mission time in the line: how soon a stopped agent's drone held is read off it.
      if (d.bridge.phase() == px4::Bridge::Phase::Engaged && d.bridge.holding() != was_holding)
        spdlog::info("drone {}: {} at mission time {:.3f} s", id,
                     d.bridge.holding() ? "holds (no fresh plan)" : "flies its plan", 1e-9 * static_cast<double>(t));
      for (std::size_t i = 0; i < out.commands.size(); ++i) {
        spdlog::info("drone {}: asking PX4 to {}", id, px4::to_string(out.command_kinds[i]));
        d.link->write(out.commands[i]);
      }
      if (out.heartbeat) d.link->write(*out.heartbeat);
      if (out.setpoint) d.link->write(*out.setpoint);
      if (d.bridge.phase() != d.logged) {
        d.logged = d.bridge.phase();
        spdlog::info("drone {}: {}{}", id, px4::to_string(d.logged),
                     d.logged == px4::Bridge::Phase::Left ? " (" + d.bridge.left_reason() + ")" : "");
      }
      if (out.leave) {
        spdlog::warn("drone {}: leaves the swarm: {}", id, *out.leave);
        formation::SwarmEvent e;
        e.kind = formation::SwarmEvent::Kind::Leave;
        e.agents = {id};
        e.reason = "px4: " + *out.leave;
        msg::SwarmEvent m;
        msgs::to_msg(e, m);
        m.event_id(util::unique_event_id(static_cast<std::uint64_t>(id)));
        events_out->write(m);
      }
    }
  }
  for (auto& [id, d] : drones) {
    const px4::BridgeStats& s = d.bridge.stats();
    spdlog::info(
        "drone {}: {}; {} setpoints ({} following, {} holding), {} holds; plan to setpoint {}; PX4 samples: "
        "odometry {} taken, {} dropped; status {} taken, {} dropped",
        id, px4::to_string(d.bridge.phase()), s.setpoints, s.followed, s.held, s.holds,
        util::spread(s.plan_wait_ms, "ms"), d.link->accepted(px4::Stream::Odometry),
        d.link->dropped(px4::Stream::Odometry), d.link->accepted(px4::Stream::Status),
        d.link->dropped(px4::Stream::Status));
  }
  spdlog::info("plans: {} accepted, {} dropped; events: {} accepted, {} dropped", plans->accepted(), plans->dropped(),
               events->accepted(), events->dropped());
  return 0;
}

int check(const Options& options, double seconds) {
  dds::Participant node(dds::NodeOptions("dg-px4-check", options.ids.front()));
  struct Heard {
    std::mutex mutex;
    std::optional<px4::WorldPose> pose;
    std::optional<px4_msgs::msg::VehicleStatus> status;
  };
  std::map<int, Heard> heard;
  std::map<int, std::unique_ptr<px4_link::Link>> links;
  for (const int id : options.ids) {
    Heard& h = heard[id];
    px4_link::Handlers handlers;
    handlers.odometry = [&h](const px4_msgs::msg::VehicleOdometry& m) {
      std::lock_guard<std::mutex> lock(h.mutex);
      h.pose = px4::to_world(m);
    };
    handlers.status = [&h](const px4_msgs::msg::VehicleStatus& m) {
      std::lock_guard<std::mutex> lock(h.mutex);
      h.status = m;
    };
    links[id] = std::make_unique<px4_link::Link>(node, px4::px4_namespace(options.ns_pattern, id),
                                                 px4_link::Side::Monitor, std::move(handlers));
  }
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end && util::sleep_while_running(std::chrono::milliseconds(100))) {
  }
  int code = 0;
  for (const int id : options.ids) {
    Heard& h = heard[id];
    std::lock_guard<std::mutex> lock(h.mutex);
    const std::string ns = px4::px4_namespace(options.ns_pattern, id);
    std::printf("drone %d: rt/%s/fmu/out: %d odometry and %d status writers found\n", id, ns.c_str(),
                links[id]->matched(px4::Stream::Odometry), links[id]->matched(px4::Stream::Status));
    if (h.pose)
      std::printf("  odometry: at (%.2f, %.2f, %.2f) m ENU, %.2f m/s, heading %.0f deg\n", h.pose->p.x(), h.pose->p.y(),
                  h.pose->p.z(), h.pose->v.norm(), h.pose->yaw * 180 / M_PI);
    else
      std::printf("  odometry: none heard (%s)\n", px4::wire_name(ns, px4::Stream::Odometry).topic.c_str());
    if (h.status) {
      const int sys = h.status->system_id();
      std::printf("  status: %s, %s%s, system id %d%s, preflight checks %s\n",
                  h.status->arming_state() == S::ARMING_STATE_ARMED ? "armed" : "disarmed",
                  px4::nav_state_name(h.status->nav_state()).c_str(), h.status->failsafe() ? " (failsafe)" : "", sys,
                  sys == system_id_of(options, id) ? "" : " (not the --system-id the bridge would command!)",
                  h.status->pre_flight_checks_pass() ? "pass" : "fail");
      if (sys != system_id_of(options, id)) code = 1;
    } else {
      std::printf("  status: none heard (%s)\n", px4::wire_name(ns, px4::Stream::Status).topic.c_str());
    }
    if (!h.pose || !h.status) code = 1;
  }
  std::fflush(stdout);
  return code;
}

}  // namespace dg::px4_node
