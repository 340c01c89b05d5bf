#include "report/mcap_export.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <stdexcept>

#include "report/mcap_writer.hpp"

namespace dg::report {

namespace {

using foxglove::to_ns;

struct Message {
  std::uint16_t channel;
  std::uint64_t t_ns;
  std::string data;
};

void drone_messages(const Run& run, std::uint16_t channel, std::vector<Message>& out) {
  // Every state time, in order, with the drones recorded then.
  std::map<std::uint64_t, std::vector<std::pair<int, Vec3>>> frames;
  for (const auto& [id, track] : run.agents)
    for (std::size_t i = 0; i < track.t.size(); ++i) frames[to_ns(track.t[i])].emplace_back(id, track.p[i]);
  std::set<int> shown;
  for (const auto& [ns, drones] : frames) {
    std::set<int> now, gone;
    for (const auto& d : drones) now.insert(d.first);
    std::set_difference(shown.begin(), shown.end(), now.begin(), now.end(), std::inserter(gone, gone.end()));
    out.push_back({channel, ns, foxglove::drones_scene(ns, drones, run.world.agent_radius, gone).dump()});
    shown = std::move(now);
  }
}

void path_messages(const Run& run, std::uint16_t channel, std::vector<Message>& out) {
  // Second k holds the states with floor(t) = k, after the last point of second k - 1 so the strips join.
  std::map<long, nlohmann::json> seconds;  // k -> entities
  for (const auto& [id, track] : run.agents) {
    std::map<long, std::vector<Vec3>> strips;
    for (std::size_t i = 0; i < track.t.size(); ++i) {
      const long k = static_cast<long>(std::floor(track.t[i]));
      auto& strip = strips[k];
      if (strip.empty() && i > 0) strip.push_back(track.p[i - 1]);
      strip.push_back(track.p[i]);
    }
    for (const auto& [k, strip] : strips) seconds[k].push_back(foxglove::path_entity(to_ns(k + 1.0), id, k, strip));
  }
  double end = 0;
  for (const auto& [id, track] : run.agents) end = std::max(end, track.t.back());
  for (auto& [k, entities] : seconds)
    out.push_back({channel, to_ns(std::min(k + 1.0, end)), foxglove::scene(entities).dump()});
}

}  // namespace

void write_mcap(const Run& run, const foxglove::Schemas& schemas, const std::string& path) {
  std::ofstream file(path, std::ios::binary);
  if (!file) throw std::runtime_error(path + ": cannot write");
  McapWriter mcap(file, "deformguide dg-report",
                  256 << 10);  // several chunks even for a short run: readers seek by chunk
  // One schema record per schema name, one channel per foxglove channel; no /map without maps.
  std::map<std::string, std::uint16_t> schema_ids;
  std::vector<std::uint16_t> ids;
  for (const auto& c : foxglove::channels(schemas)) {
    if (c.topic == "/map" && run.maps.empty()) break;
    if (!schema_ids.count(c.schema_name))
      schema_ids[c.schema_name] = mcap.add_schema(c.schema_name, "jsonschema", c.schema);
    ids.push_back(mcap.add_channel(schema_ids[c.schema_name], c.topic, "json"));
  }
  std::vector<Message> messages{{ids[foxglove::kWorld], 0, foxglove::world_scene(run.world).dump()}};
  drone_messages(run, ids[foxglove::kDrones], messages);
  path_messages(run, ids[foxglove::kPaths], messages);
  const auto& x = run.dvs.column("x");
  const auto &y = run.dvs.column("y"), &z = run.dvs.column("z");
  const auto &r = run.dvs.column("r"), &alpha = run.dvs.column("alpha");
  for (std::size_t i = 0; i < run.dvs.t.size(); ++i)
    messages.push_back({ids[foxglove::kDvs], to_ns(run.dvs.t[i]),
                        foxglove::dvs_message(run.dvs.t[i], {x[i], y[i], z[i]}, r[i], alpha[i]).dump()});
  const auto& e_dist = run.safety.column("e_dist");
  const auto& agent_d = run.safety.column("min_agent_distance");
  const auto& clearance = run.safety.column("min_obstacle_clearance");
  for (std::size_t i = 0; i < run.safety.t.size(); ++i)
    messages.push_back(
        {ids[foxglove::kSafety], to_ns(run.safety.t[i]),
         foxglove::safety_message(run.safety.t[i], e_dist[i], agent_d[i], clearance[i], run.world.agent_radius)
             .dump()});
  for (const auto& e : run.events)
    messages.push_back({ids[foxglove::kEvents], to_ns(e.t), foxglove::event_message(e).dump()});
  for (const auto& m : run.maps)
    messages.push_back({ids[foxglove::kMap], to_ns(m.t), foxglove::point_cloud(to_ns(m.t), m.points).dump()});
  std::stable_sort(messages.begin(), messages.end(),
                   [](const Message& a, const Message& b) { return a.t_ns < b.t_ns; });
  for (const auto& m : messages) mcap.write(m.channel, m.t_ns, m.data);
  mcap.close();
  if (!file) throw std::runtime_error(path + ": cannot write");
}

}  // namespace dg::report
