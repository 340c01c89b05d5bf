#include "viz/viz_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <fstream>
#include <mutex>
#include <thread>
#include <nlohmann/json.hpp>
#include <utility>
#include <vector>

#include "OccupancyMap.h"
#include "dds/node.hpp"
#include "hear/swarm_readers.hpp"
#include "map/occupancy_map.hpp"
#include "msgs/convert.hpp"
#include "report/assets.hpp"
#include "report/html.hpp"
#include "report/view.hpp"
#include "runner/intake.hpp"
#include "runner/recording.hpp"
#include "scenario/scenario.hpp"
#include "util/process.hpp"
#include "viz/live.hpp"
#include "viz/server.hpp"

namespace dg::viz {

namespace {

namespace fg = report::foxglove;

void write_stats(const std::string& path, const ServerStats& s) {
  const nlohmann::json j = {
      {"clients_total", s.clients_total},       {"frames_sent", s.frames_sent},
      {"frames_dropped", s.frames_dropped},     {"clients_closed_for_bad_input", s.clients_closed_for_bad_input},
      {"queued_bytes_max", s.queued_bytes_max}, {"latency_samples", s.latency_samples},
      {"latency_p50_ms", s.latency_p50_ms},     {"latency_p99_ms", s.latency_p99_ms},
      {"latency_max_ms", s.latency_max_ms}};
  std::ofstream out(path);
  if (!(out << j.dump(2) << '\n')) spdlog::error("cannot write {}", path);
}

}  // namespace

int run(const NodeOptions& options) {
  const scenario::Scenario sc = scenario::load_scenario(options.scenario);
  const report::World world =
      report::parse_world(runner::world_json(sc.world, sc.goal, sc.agents.radius), options.scenario);

  ServerOptions server_options;
  server_options.bind = options.bind;
  server_options.port = options.port;
  server_options.client_buffer_bytes = options.client_buffer_mib << 20;
  server_options.max_clients = options.max_clients;
  server_options.page = report::html_page(report::live_view(world, sc.name), report::read_asset("report.js"), "'self'");
  // /world and /map: a client subscribing late still gets the latest; the events: every one.
  std::vector<Keep> keep(fg::kMap + 1, Keep::None);
  keep[fg::kWorld] = keep[fg::kMap] = Keep::Last;
  keep[fg::kEvents] = Keep::All;
  Server server(
      server_options,
      fg::channels({report::read_asset("foxglove/SceneUpdate.json"), report::read_asset("foxglove/PointCloud.json")}),
      keep);

  LiveChannels live(sc.agents.radius, [&](std::size_t c, std::uint64_t t, std::string j, std::int64_t origin) {
    server.publish(c, t, std::move(j), origin);
  });
  live.world(world);
  runner::MissionMeter meter(sc.world, sc.agents.radius, sc.goal, &live);
  runner::SwarmIntake intake(meter);

  dds::Participant node(dds::NodeOptions("dg-viz", msg::SENDER_RECORD));
  std::atomic<std::int64_t> last_odometry_wall{0};  // the newest sample a /drones frame can show
  hear::SwarmReaders readers(node, intake, [&] { last_odometry_wall = util::MissionClock::wall_ns(); });
  std::mutex map_mutex;
  std::optional<std::pair<std::int64_t, msg::OccupancyMap>> latest_map;  // each map is the whole map so far
  auto maps = node.reader(dds::topic::OccupancyMap, [&](const msg::OccupancyMap& m) {
    std::lock_guard<std::mutex> lock(map_mutex);
    latest_map.emplace(node.clock().now_ns(), m);
  });
  spdlog::info("dg-viz: http://{}:{}/ (live page), ws://{}:{}/ (Foxglove) for {} on domain {} ({})", options.bind,
               server.port(), options.bind, server.port(), sc.name, node.domain(), node.profile());

  // /drones and the Time frames at 20 Hz of wall time, whatever the mission's time scale, on a thread
  // of their own: the meter's samples and a map's decoding do not hold them up.
  std::thread frames([&] {
    const auto period = std::chrono::milliseconds(50);
    for (auto next = std::chrono::steady_clock::now(); util::running();) {
      next = std::max(next + period, std::chrono::steady_clock::now());
      std::this_thread::sleep_until(next);
      const std::int64_t now = node.clock().now_ns();
      const auto t = intake.mission_time(now);
      if (!t) continue;
      live.drones(*t, intake.states(now), last_odometry_wall);
      server.time(fg::to_ns(*t));
    }
  });
  std::uint64_t undecoded_maps = 0;
  while (util::sleep_while_running(std::chrono::milliseconds(10))) {
    if (!intake.advance(node.clock().now_ns())) continue;
    std::optional<std::pair<std::int64_t, msg::OccupancyMap>> m;
    {
      std::lock_guard<std::mutex> lock(map_mutex);
      m.swap(latest_map);
    }
    if (!m) continue;
    try {
      live.map(*intake.mission_time(m->first), msgs::from_msg(m->second));
    } catch (const map::MapDecodeError& e) {
      ++undecoded_maps;
      spdlog::warn("map from sender {} not shown: {}", m->second.header().sender(), e.what());
    }
  }
  frames.join();
  const ServerStats s = server.stats();
  spdlog::info(
      "dg-viz: {} clients; {} frames sent, {} dropped for slow clients; {} clients closed for bad input; sample to "
      "frame p50 {:.1f} ms, p99 {:.1f} ms; dropped invalid samples: {}, maps {} (and {} not decoded)",
      s.clients_total, s.frames_sent, s.frames_dropped, s.clients_closed_for_bad_input, s.latency_p50_ms,
      s.latency_p99_ms, nlohmann::json(readers.dropped()).dump(), maps->dropped(), undecoded_maps);
  if (!options.stats.empty()) write_stats(options.stats, s);
  return 0;
}

}  // namespace dg::viz
