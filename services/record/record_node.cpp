#include "record/record_node.hpp"

#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <utility>
#include <vector>

#include "OccupancyMap.h"
#include "dds/node.hpp"
#include "hear/swarm_readers.hpp"
#include "map/occupancy_map.hpp"
#include "msgs/convert.hpp"
#include "runner/intake.hpp"
#include "runner/recording.hpp"
#include "scenario/scenario.hpp"
#include "util/process.hpp"

namespace dg::record {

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
  runner::SwarmIntake intake(meter);
  hear::SwarmReaders readers(node, intake);
  std::mutex maps_mutex;
  std::vector<std::pair<std::int64_t, msg::OccupancyMap>> maps_in;  // decoded by the loop, not on the DDS thread
  auto maps = node.reader(dds::topic::OccupancyMap, [&](const msg::OccupancyMap& m) {
    const std::int64_t now = node.clock().now_ns();
    std::lock_guard<std::mutex> lock(maps_mutex);
    // Each map is the whole map so far: before the mission starts only the latest one matters.
    if (!intake.mission_time(now)) maps_in.clear();
    maps_in.emplace_back(now, m);
  });
  std::uint64_t undecoded_maps = 0;
  spdlog::info("recording into {} on domain {} ({}){}", options.out, node.domain(), node.profile(),
               sc ? ", metrics for " + sc->name : "");

  // Each with its own participant id from the top of the range, which dg-launch hands out from the bottom.
  struct Repair {
    std::unique_ptr<dds::Participant> node;
    std::unique_ptr<hear::StateReaders> states;
  };
  std::vector<Repair> repairs;
  std::int64_t repaired_ns = 0;
  bool done_written = false;
  while (util::sleep_while_running(std::chrono::milliseconds(10))) {
    const std::int64_t now = node.clock().now_ns();
    if (const std::vector<int> unheard = intake.unheard(now, options.repair_after_s);
        !unheard.empty() && repairs.size() < kMaxRepairs && now - repaired_ns >= util::to_ns(options.repair_after_s)) {
      dds::NodeOptions again("dg-record", msg::SENDER_RECORD);
      again.participant_id = dds::kParticipantIds - 1 - static_cast<int>(repairs.size());
      Repair r{std::make_unique<dds::Participant>(again), nullptr};
      r.states = std::make_unique<hear::StateReaders>(*r.node, intake, unheard);
      spdlog::warn("drone(s) {} joined and never heard for {} s: listening for them on a new participant (id {})",
                   fmt::join(unheard, ", "), options.repair_after_s, again.participant_id);
      repairs.push_back(std::move(r));
      repaired_ns = now;
    }
    const auto t_last = intake.advance(now, [&](double t) {
      // Where dg-run --inproc stops: every event of the scenario played, recovered, and the swarm
      // formed at the goal. dg-launch ends the mission on this file.
      if (sc && !done_written && meter.done(sc->events.size() + 1)) {
        std::ofstream(options.out + "/done.json") << "{\"t\": " << t << "}\n";
        done_written = true;
        spdlog::info("t = {:.2f} s: mission done (every event recovered, formed at the goal)", t);
      }
    });
    if (!t_last) continue;
    std::vector<std::pair<std::int64_t, msg::OccupancyMap>> due_maps;
    {
      std::lock_guard<std::mutex> lock(maps_mutex);
      due_maps.swap(maps_in);
    }
    // Decoding takes milliseconds: the DDS threads need not wait for it.
    for (const auto& [ns, m] : due_maps) {
      const double t = *intake.mission_time(ns);
      try {
        recording.map(t, msgs::from_msg(m));
      } catch (const map::MapDecodeError& e) {
        ++undecoded_maps;
        spdlog::warn("t = {:.2f} s: map from sender {} not recorded: {}", t, m.header().sender(), e.what());
      }
    }
  }
  metrics::Summary s = meter.summary(sc ? sc->time_limit : 0.0);
  s.sim_seconds = metrics::kMaxSamplePeriod * static_cast<double>(intake.samples());
  s.dropped_samples = readers.dropped();
  s.dropped_samples["maps"] = maps->dropped_by_reason();
  if (undecoded_maps > 0) s.dropped_samples["maps"]["not decoded"] = undecoded_maps;
  if (sc) recording.summary(s);
  spdlog::info("recorded {:.1f} s of mission; dropped samples: {}", s.sim_seconds,
               nlohmann::json(s.dropped_samples).dump());
  return 0;
}

}  // namespace dg::record
