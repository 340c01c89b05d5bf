#include "sim/sim_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <map>
#include <mutex>
#include <set>
#include <tuple>

#include "AgentTrajectory.h"
#include "FormationAssignment.h"
#include "Odometry.h"
#include "PointCloud.h"
#include "SwarmEvent.h"
#include "dds/node.hpp"
#include "msgs/convert.hpp"
#include "px4/autopilot.hpp"
#include "px4/link.hpp"
#include "px4/names.hpp"
#include "sim/cut_off.hpp"
#include "sim/world.hpp"
#include "util/percentile.hpp"
#include "util/process.hpp"
#include "util/seed.hpp"
#include "util/yaml.hpp"

namespace dg::sim_node {

namespace {

struct Drone {
  sim::Vehicle vehicle;  // flies the latest trajectory
  sim::Lidar lidar;
  std::int64_t next_scan_ns = 0;
  safety::Guard* guard = nullptr;           // guards' own, between its plans and its vehicle
  std::optional<px4::Autopilot> autopilot;  // --px4: flies `vehicle` on PX4's rules
};

// PX4's client publishes vehicle_status at up to 5 Hz (its dds_topics.yaml); the emulated PX4 at
// that rate and at once on a change of arming, mode or failsafe.
constexpr std::int64_t kStatusPeriodNs = 200'000'000;

void log_autopilot(int id, const px4::Autopilot& a) {
  const px4::AutopilotStats& s = a.stats();
  spdlog::info(
      "drone {}: the emulated PX4 heard {} heartbeats (largest gap in offboard {:.3f} s) and flew {} setpoints "
      "(intervals {}); {} failsafes, {} commands refused",
      id, s.heartbeats, s.max_heartbeat_gap_s, s.setpoints, util::spread(s.setpoint_interval_ms, "ms"), s.failsafes,
      s.refused);
}

// A drone's own writers: odometry, truth and scans travel in its partition (dds::TopicInfo::per_drone).
struct Outputs {
  std::unique_ptr<dds::Writer<msg::Odometry>> odom, truth;
  std::unique_ptr<dds::Writer<msg::PointCloud>> scan;
  std::unique_ptr<px4_link::Link> px4;  // --px4: the emulated PX4's topics, instead of odom
  std::int64_t status_ns = 0;           // when the last VehicleStatus went out
  std::tuple<bool, int, bool> said{};   // armed, nav_state, failsafe it said
};

msg::Odometry odometry(int id, const sim::VehicleState& x) {
  msg::Odometry m;
  m.agent(id);
  m.position(msgs::to_vec3(x.p));
  m.velocity(msgs::to_vec3(x.v));
  m.acceleration(msgs::to_vec3(x.a));
  m.yaw(0.0);
  return m;
}

// Plans that reach dg-sim after their start and change what the drone flies: it flew the previous
// plan until then, so it switches mid-flight, and the ideal vehicle jumps by the two plans'
// difference. A host republishing its previous plan (KeptPrevious) changes nothing and is not
// counted. Logged so a run tells; dg-launch sizes dg-agent's --lead so that this stays rare.
struct LatePlans {
  static constexpr double kWarnM = 0.1, kWarnMps = 0.5;
  std::uint64_t count = 0, warned = 0;
  double latest_s = 0, largest_m = 0, largest_mps = 0;

  void note(int id, const sim::Vehicle& v, const traj::Trajectory& plan) {
    const double late_s = 1e-9 * static_cast<double>(v.time_ns() - plan.t0_ns());
    if (late_s <= 0) return;
    const double t = plan.local_time(v.time_ns());
    const double jump_m = (plan.position(t) - v.state().p).norm(), jump_mps = (plan.velocity(t) - v.state().v).norm();
    if (jump_m < 1e-3 && jump_mps < 1e-2) return;
    ++count;
    latest_s = std::max(latest_s, late_s);
    largest_m = std::max(largest_m, jump_m);
    largest_mps = std::max(largest_mps, jump_mps);
    if (jump_m < kWarnM && jump_mps < kWarnMps) return;
    ++warned;
    spdlog::warn("drone {}: a plan arrived {:.3f} s after its start, {:.2f} m and {:.2f} m/s from the drone's state",
                 id, late_s, jump_m, jump_mps);
  }
};

}  // namespace

int run(const Options& options) {
  const auto world = sim::World::from_yaml(util::Yaml::load_file(options.scenario)["world"]);
  // Bad parameters fail here rather than in the first JOIN's callback.
  sim::Lidar{options.lidar};
  sim::make_vehicle(options.flight, options.lidar.seed, 0, Eigen::Vector3d::Zero(), 0);
  dds::Participant node(dds::NodeOptions("dg-sim", msg::SENDER_SIM));
  std::mutex mutex;
  std::map<int, Drone> drones;
  std::optional<safety::GuardSet> guards;  // none: the vehicles fly the plans unfiltered
  if (options.filter) guards.emplace(*options.filter);

  std::map<int, Outputs> outputs;  // main loop only: DDS entities are not made in a callback
  const std::set<int> ours(options.ids.begin(), options.ids.end());
  sim::CutOff cut_off(options.unheard_restart_s);
  auto events = node.reader(dds::topic::SwarmEvent, [&](const msg::SwarmEvent& m) {
    // A drone dg-paas takes as gone for its planner's silence flies on: its vehicle is still there.
    if (formation::inferred_leave(msgs::from_msg(m))) return;
    std::lock_guard<std::mutex> lock(mutex);
    for (std::size_t i = 0; i < m.agents().size(); ++i) {
      const int id = m.agents()[i];
      const bool our = ours.empty() || ours.count(id);
      if (m.kind() == msg::LEAVE) {
        if (our && drones.count(id) && drones.at(id).autopilot) log_autopilot(id, *drones.at(id).autopilot);
        if (our) drones.erase(id);
        if (guards) guards->remove(id);
      } else if (our && !drones.count(id)) {
        cut_off.on_join(id);
        // Independent noise per drone, seeded as in dg-run: the same whatever the join order. The
        // shared gust is a function of mission time: the same in every dg-sim of a run.
        sim::LidarParams lidar = options.lidar;
        lidar.seed = util::stream_seed(options.lidar.seed, id, util::kLidarStream);
        auto& d = drones
                      .emplace(id, Drone{sim::make_vehicle(options.flight, options.lidar.seed, id,
                                                           msgs::from_vec3(m.positions()[i]), node.clock().now_ns()),
                                         sim::Lidar(lidar), 0, nullptr, std::nullopt})
                      .first->second;
        if (guards) {
          d.guard = &guards->add(id);
          d.vehicle.set_guard(d.guard);
        }
        if (options.px4) d.autopilot.emplace(d.vehicle, id + 1, world.ground_z(), options.autopilot);
      }
    }
  });
  auto assignments = node.reader(dds::topic::FormationAssignment, [&](const msg::FormationAssignment& m) {
    std::lock_guard<std::mutex> lock(mutex);
    for (const auto& slot : m.slots())
      if (ours.empty() || ours.count(slot.agent())) cut_off.on_assigned(slot.agent());
  });
  LatePlans late;
  std::unique_ptr<dds::Reader<msg::AgentTrajectory>> plans;  // none with --px4: PX4 flies setpoints
  if (!options.px4)
    plans = node.reader(
        dds::topic::AgentTrajectory,
        [&](const msg::AgentTrajectory& m) {
          std::lock_guard<std::mutex> lock(mutex);
          const auto it = drones.find(m.agent());
          if (it == drones.end()) return;
          auto plan = msgs::from_msg(m);
          late.note(m.agent(), it->second.vehicle, plan);
          it->second.vehicle.set_plan(std::move(plan));
        },
        options.ids);
  // Every drone's odometry, this process's own included (it comes back through DDS): what each of
  // its drones' guards hears of the others, the estimate of the level's delay ago. Kept aside under
  // a lock of its own: the main loop writes odometry holding `mutex`, and Fast DDS delivers a
  // process's own samples on the writing thread.
  const std::int64_t delay_ns = static_cast<std::int64_t>(1e9 * options.flight.disturbance.delay);
  std::mutex heard_mutex;
  std::vector<std::tuple<int, safety::Mover, std::int64_t>> heard;
  std::unique_ptr<dds::Reader<msg::Odometry>> neighbours;
  if (guards)
    neighbours = node.reader(dds::topic::Odometry, [&](const msg::Odometry& m) {
      std::lock_guard<std::mutex> lock(heard_mutex);
      heard.emplace_back(m.agent(), safety::Mover{msgs::from_vec3(m.position()), msgs::from_vec3(m.velocity())},
                         m.header().stamp_ns() - delay_ns);
    });
  spdlog::info("world {} with {} boxes and {} cylinders; drones enter by JOIN events", options.scenario,
               world.boxes().size(), world.cylinders().size());

  const auto odom_period = std::chrono::duration<double>(1.0 / options.odom_hz);
  const auto scan_period_ns = static_cast<std::int64_t>(1e9 / options.lidar.rate_hz);
  int code = 0;
  while (util::sleep_while_running(std::chrono::duration_cast<std::chrono::nanoseconds>(odom_period))) {
    if (plans) {  // with --px4 the plans go to the bridges, not here
      const std::int64_t now = node.clock().now_ns();
      std::optional<std::string> why;
      {
        std::lock_guard<std::mutex> lock(mutex);
        cut_off.update(now, !drones.empty(), plans->accepted() > 0);
        why = cut_off.why(now);
      }
      if (why) {
        spdlog::error("{} for {} s; exiting to be started again", *why, options.unheard_restart_s);
        code = util::kExitUnheard;
        break;
      }
    }
    std::vector<int> joined;
    {
      std::lock_guard<std::mutex> lock(mutex);
      for (const auto& [id, drone] : drones)
        if (!outputs.count(id)) joined.push_back(id);
    }
    // Outside the lock: creating a writer waits for Fast DDS's threads, which may be waiting for
    // the lock in a callback (the mission stopped at the first join).
    for (int id : joined) {
      Outputs& o = outputs[id];
      o.truth = node.writer(dds::topic::Truth, id);
      o.scan = node.writer(dds::topic::Scan, id);
      if (!options.px4) {
        o.odom = node.writer(dds::topic::Odometry, id);
        continue;
      }
      // What the bridge writes, applied to the drone's PX4 on the DDS thread, as plans are.
      const auto with = [&, id](auto&& f) {
        std::lock_guard<std::mutex> lock(mutex);
        const auto it = drones.find(id);
        if (it != drones.end()) f(*it->second.autopilot, node.clock().now_ns());
      };
      px4_link::Handlers h;
      h.heartbeat = [with](const px4_msgs::msg::OffboardControlMode&) {
        with([](px4::Autopilot& a, std::int64_t t) { a.on_heartbeat(t); });
      };
      h.setpoint = [with](const px4_msgs::msg::TrajectorySetpoint& m) {
        with([&](px4::Autopilot& a, std::int64_t t) { a.on_setpoint(m, t); });
      };
      h.command = [with, id](const px4_msgs::msg::VehicleCommand& m) {
        with([&](px4::Autopilot& a, std::int64_t t) {
          std::string why;
          const auto answer = a.on_command(m, t, &why);
          if (answer == px4::Autopilot::Answer::Denied)
            spdlog::warn("drone {}: PX4 refused command {}: {}", id, m.command(), why);
          else if (answer == px4::Autopilot::Answer::Accepted)
            spdlog::info("drone {}: PX4 took command {} ({}, {})", id, m.command(), m.param1(), m.param2());
        });
      };
      o.px4 = std::make_unique<px4_link::Link>(node, px4::px4_namespace("px4_{id}", id), px4_link::Side::Autopilot,
                                               std::move(h));
    }
    std::vector<std::tuple<int, safety::Mover, std::int64_t>> news;
    {
      std::lock_guard<std::mutex> lock(heard_mutex);
      news.swap(heard);
    }
    std::lock_guard<std::mutex> lock(mutex);
    for (const auto& [id, m, stamp] : news) guards->on_odometry(id, m, stamp);
    const std::int64_t now = node.clock().now_ns();
    for (auto& [id, drone] : drones) {
      const auto out = outputs.find(id);
      if (out == outputs.end()) continue;  // joined just now: next period
      msg::Odometry truth;
      if (drone.autopilot) {
        px4::Autopilot& a = *drone.autopilot;
        a.advance(now);
        Outputs& o = out->second;
        o.px4->write(a.odometry());
        const std::tuple<bool, int, bool> says{a.armed(), a.nav_state(), a.failsafe()};
        if (says != o.said || now - o.status_ns >= kStatusPeriodNs) {
          o.px4->write(a.status());
          o.said = says;
          o.status_ns = now;
        }
      } else {
        drone.vehicle.advance(now);
        msg::Odometry estimate = odometry(id, drone.vehicle.estimate());
        out->second.odom->write(estimate);
      }
      truth = odometry(id, drone.vehicle.state());
      out->second.truth->write(truth);
      if (now < drone.next_scan_ns) continue;
      drone.next_scan_ns = now + scan_period_ns;
      const auto scan = sim::registered_scan(drone.lidar, world, drone.vehicle);
      if (drone.guard) drone.guard->on_scan(scan.origin, scan.points);
      msg::PointCloud cloud;
      msgs::to_msg(id, map::Cloud{scan.origin, scan.points}, cloud);
      out->second.scan->write(cloud);
    }
  }
  if (guards) {
    const safety::FilterStats f = guards->stats();
    spdlog::info("safety filter: {} of {} control steps changed, by up to {:.2f} m/s^2", f.activations, f.calls,
                 f.max_correction);
  }
  for (const auto& [id, drone] : drones)
    if (drone.autopilot) log_autopilot(id, *drone.autopilot);
  if (plans)
    spdlog::info("events: {} applied, {} dropped; trajectories: {} accepted, {} dropped", events->accepted(),
                 events->dropped(), plans->accepted(), plans->dropped());
  else
    spdlog::info("events: {} applied, {} dropped", events->accepted(), events->dropped());
  spdlog::info(
      "{} new plans arrived after their start (up to {:.3f} s of mission time; the state jumped up to "
      "{:.2f} m, {:.2f} m/s; {} warned)",
      late.count, late.latest_s, late.largest_m, late.largest_mps, late.warned);
  return code;
}

}  // namespace dg::sim_node
