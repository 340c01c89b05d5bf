#pragma once
// The swarm as Foxglove's messages, JSON-encoded: one code for the MCAP export of a finished run
// (mcap_export.hpp) and for dg-viz's live channels (viz/live.hpp). Timestamps are nanoseconds on
// the caller's clock (mission time in both). The channels:
//   /world   foxglove.SceneUpdate  obstacles (cubes, cylinders), the mission box, the goal
//   /drones  foxglove.SceneUpdate  a sphere of radius r_a and a label per drone; a drone gone is deleted
//   /paths   foxglove.SceneUpdate  each drone's path over one second as a line strip that stays, so the
//                                  flown paths grow as the mission plays
//   /dvs     deformguide.Dvs       the virtual structure: centre, scale r, affine alpha
//   /safety  deformguide.Safety   e_dist, minimum agent distance and obstacle clearance (null when
//                                  there is nothing to measure) and the two collision limits
//   /events  deformguide.Event    every join and leave
//   /map     foxglove.PointCloud  the swarm map's occupied voxel centres (float32 x, y, z)
#include <cstdint>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "report/run_folder.hpp"

namespace dg::report::foxglove {

// Foxglove's own JSON schemas (read_asset: foxglove/NAME.json).
struct Schemas {
  std::string scene_update, point_cloud;
};

struct Channel {
  std::string topic, schema_name, schema;  // JSON schema; the messages are JSON
};
enum ChannelIndex { kWorld, kDrones, kPaths, kDvs, kSafety, kEvents, kMap };
// Every channel above, in ChannelIndex order.
std::vector<Channel> channels(const Schemas& schemas);

nlohmann::json world_scene(const World& w);
// drones: every drone shown now; gone: those shown before and not now, deleted.
nlohmann::json drones_scene(std::uint64_t ns, const std::vector<std::pair<int, Vec3>>& drones, double agent_radius,
                            const std::set<int>& gone);
// One drone's path over mission second `second` (its strip, joined to the second before).
nlohmann::json path_entity(std::uint64_t ns, int id, long second, const std::vector<Vec3>& strip);
// A scene of entities (path_entity), kept until replaced.
nlohmann::json scene(const nlohmann::json& entities);
nlohmann::json dvs_message(double t, const Vec3& position, double r, double alpha);
// Non-finite distances are written null.
nlohmann::json safety_message(double t, double e_dist, double min_agent_distance, double min_obstacle_clearance,
                              double agent_radius);
nlohmann::json event_message(const Event& e);
nlohmann::json point_cloud(std::uint64_t ns, const std::vector<Vec3>& points);

// Seconds as non-negative nanoseconds.
std::uint64_t to_ns(double t);

}  // namespace dg::report::foxglove
