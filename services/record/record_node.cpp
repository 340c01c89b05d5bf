#include "record/record_node.hpp"

#include <spdlog/spdlog.h>

#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <set>

#include "DvsTrajectory.h"
#include "FormationAssignment.h"
#include "OccupancyMap.h"
#include "Odometry.h"
#include "SwarmEvent.h"
#include "dds/node.hpp"
#include "map/occupancy_map.hpp"
#include "msgs/convert.hpp"
#include "runner/meter.hpp"
#include "scenario/scenario.hpp"
#include "util/process.hpp"

namespace dg::record {

namespace {

// What the DDS threads hand over; the 100 Hz loop applies it in mission time order.
struct Inbox {
  std::mutex mutex;
  std::optional<std::int64_t> t0_ns;           // the first JOIN
  std::map<int, runner::StampedState> drones;  // every drone heard; the meter picks who is flying
  std::set<int> true_state;                    // drones whose truth dg-sim publishes
  std::optional<traj::Trajectory> dvs;
  std::vector<std::pair<std::int64_t, formation::Assignment>> assignments;
  std::vector<std::pair<std::int64_t, formation::SwarmEvent>> events;
  std::vector<std::pair<std::int64_t, msg::OccupancyMap>> maps;  // decoded by the loop, not on the DDS thread
};

}  // namespace

int run(const Options& options) {
  std::optional<scenario::Scenario> sc;
  if (!options.scenario.empty()) sc = scenario::load_scenario(options.scenario);
  runner::Recording recording(options.out);
  if (sc) recording.world(sc->world, sc->goal, sc->agents.radius);
  // Without a scenario the meter still keeps the folder; its collision check then sees no obstacles.
  runner::MissionMeter meter(
      sc ? sc->world : sim::World(Eigen::AlignedBox3d(Eigen::Vector3d::Constant(-1e6), Eigen::Vector3d::Constant(1e6))),
      sc ? sc->agents.radius : 0.2, sc ? sc->goal : Eigen::Vector3d::Zero(), &recording);

  dds::Participant node(dds::NodeOptions("dg-record", msg::SENDER_RECORD));
  Inbox in;
  // The truth where dg-sim emulates the drone, since the planners' estimate is off by the
  // localisation error; a real drone has only its odometry to go by.
  const auto heard = [&](const msg::Odometry& m, bool truth) {
    std::lock_guard<std::mutex> lock(in.mutex);
    if (truth) in.true_state.insert(m.agent());
    if (truth || !in.true_state.count(m.agent()))
      in.drones[m.agent()] = {m.header().stamp_ns(), {msgs::from_vec3(m.position()), msgs::from_vec3(m.velocity())}};
  };
  auto truth = node.reader(dds::topic::Truth, [&](const msg::Odometry& m) { heard(m, true); });
  auto odom = node.reader(dds::topic::Odometry, [&](const msg::Odometry& m) { heard(m, false); });
  auto dvs = node.reader(dds::topic::Dvs, [&](const msg::DvsTrajectory& m) {
    auto t = msgs::from_msg(m);
    std::lock_guard<std::mutex> lock(in.mutex);
    in.dvs = std::move(t);
  });
  auto assignments = node.reader(dds::topic::FormationAssignment, [&](const msg::FormationAssignment& m) {
    auto a = msgs::from_msg(m);
    std::lock_guard<std::mutex> lock(in.mutex);
    in.assignments.emplace_back(node.clock().now_ns(), std::move(a));
  });
  auto events = node.reader(dds::topic::SwarmEvent, [&](const msg::SwarmEvent& m) {
    auto e = msgs::from_msg(m);
    const std::int64_t now = node.clock().now_ns();
    std::lock_guard<std::mutex> lock(in.mutex);
    if (!in.t0_ns && e.kind == formation::SwarmEvent::Kind::Join) in.t0_ns = now;
    in.events.emplace_back(now, std::move(e));
  });
  auto maps = node.reader(dds::topic::OccupancyMap, [&](const msg::OccupancyMap& m) {
    const std::int64_t now = node.clock().now_ns();
    std::lock_guard<std::mutex> lock(in.mutex);
    // Each map is the whole map so far: before the mission starts only the latest one matters.
    if (!in.t0_ns) in.maps.clear();
    in.maps.emplace_back(now, m);
  });
  std::uint64_t undecoded_maps = 0;
  spdlog::info("recording into {} on domain {} ({}){}", options.out, node.domain(), node.profile(),
               sc ? ", metrics for " + sc->name : "");

  std::int64_t tick = 0;  // 10 ms samples since t0
  bool first_event = true;
  bool done_written = false;
  while (util::sleep_while_running(std::chrono::milliseconds(10))) {
    std::unique_lock<std::mutex> lock(in.mutex);
    if (!in.t0_ns) continue;
    const auto t_of = [&](std::int64_t ns) { return static_cast<double>(ns - *in.t0_ns) / 1e9; };
    std::vector<std::pair<double, msg::OccupancyMap>> due_maps;
    // Sample by sample on mission time (the loop may wake late), each after what happened before it;
    // behind on a starved machine, a stop still ends here and writes what was measured.
    for (const std::int64_t now = node.clock().now_ns(); *in.t0_ns + tick * 10'000'000 <= now && util::running();
         ++tick) {
      const std::int64_t t_ns = *in.t0_ns + tick * 10'000'000;
      std::size_t e = 0, a = 0;
      for (; e < in.events.size() && in.events[e].first <= t_ns; ++e) {
        const auto& [ns, event] = in.events[e];
        meter.event(t_of(ns), event, !first_event);
        first_event = false;
      }
      in.events.erase(in.events.begin(), in.events.begin() + static_cast<long>(e));
      for (; a < in.assignments.size() && in.assignments[a].first <= t_ns; ++a)
        meter.assignment(t_of(in.assignments[a].first), in.assignments[a].second);
      in.assignments.erase(in.assignments.begin(), in.assignments.begin() + static_cast<long>(a));
      std::size_t m = 0;
      for (; m < in.maps.size() && in.maps[m].first <= t_ns; ++m)
        due_maps.emplace_back(t_of(in.maps[m].first), std::move(in.maps[m].second));
      in.maps.erase(in.maps.begin(), in.maps.begin() + static_cast<long>(m));
      meter.sample(t_of(t_ns), runner::states_at(in.drones, t_ns),
                   in.dvs ? std::optional(formation::dvs_at(*in.dvs, t_ns)) : std::nullopt);
      // Where dg-run --inproc stops: every event of the scenario played, recovered, and the swarm
      // formed at the goal. dg-launch ends the mission on this file.
      if (sc && !done_written && meter.done(sc->events.size() + 1)) {
        std::ofstream(options.out + "/done.json") << "{\"t\": " << t_of(t_ns) << "}\n";
        done_written = true;
        spdlog::info("t = {:.2f} s: mission done (every event recovered, formed at the goal)", t_of(t_ns));
      }
    }
    // Decoding takes milliseconds: the DDS threads need not wait for it.
    lock.unlock();
    for (const auto& [t, m] : due_maps) {
      try {
        recording.map(t, map::OccupancyMap::decode(
                             m.octree(), Eigen::AlignedBox3d(msgs::from_vec3(m.min()), msgs::from_vec3(m.max())),
                             m.resolution()));
      } catch (const map::MapDecodeError& e) {
        ++undecoded_maps;
        spdlog::warn("t = {:.2f} s: map from sender {} not recorded: {}", t, m.header().sender(), e.what());
      }
    }
  }
  metrics::Summary s = meter.summary(sc ? sc->time_limit : 0.0);
  s.sim_seconds = 1e-2 * static_cast<double>(tick);
  if (sc) recording.summary(s);
  spdlog::info(
      "recorded {:.1f} s of mission; dropped invalid samples: truth {}, odometry {}, dvs {}, assignments {}, "
      "events {}, maps {} (and {} not decoded)",
      s.sim_seconds, truth->dropped(), odom->dropped(), dvs->dropped(), assignments->dropped(), events->dropped(),
      maps->dropped(), undecoded_maps);
  return 0;
}

}  // namespace dg::record
