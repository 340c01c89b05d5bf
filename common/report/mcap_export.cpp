#include "report/mcap_export.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <stdexcept>

#include "report/mcap_writer.hpp"

namespace dg::report {

namespace {

using nlohmann::json;

struct Message {
  std::uint16_t channel;
  std::uint64_t t_ns;
  std::string data;
};

std::uint64_t to_ns(double t) { return static_cast<std::uint64_t>(std::llround(std::max(0.0, t) * 1e9)); }
json stamp(std::uint64_t ns) { return {{"sec", ns / 1'000'000'000}, {"nsec", ns % 1'000'000'000}}; }
json xyz(double x, double y, double z) { return {{"x", x}, {"y", y}, {"z", z}}; }
json pose(double x, double y, double z) {
  return {{"position", xyz(x, y, z)}, {"orientation", {{"x", 0}, {"y", 0}, {"z", 0}, {"w", 1}}}};
}
json rgba(double r, double g, double b, double a) { return {{"r", r}, {"g", g}, {"b", b}, {"a", a}}; }

// The viewer's palette (web/report/src/colors.js, tab10), so a drone has one colour everywhere.
json agent_color(int id) {
  static const unsigned kPalette[] = {0x1f77b4, 0xff7f0e, 0x2ca02c, 0xd62728, 0x9467bd,
                                      0x8c564b, 0xe377c2, 0x17becf, 0xbcbd22, 0x7f7f7f};
  const unsigned c = kPalette[static_cast<unsigned>(id) % 10];
  return rgba(((c >> 16) & 0xff) / 255.0, ((c >> 8) & 0xff) / 255.0, (c & 0xff) / 255.0, 1.0);
}

// Every field foxglove.SceneEntity requires, no primitives yet, kept until replaced (lifetime 0).
json entity(std::uint64_t ns, const std::string& id) {
  json e = {{"timestamp", stamp(ns)}, {"frame_id", "world"},   {"id", id},
            {"lifetime", stamp(0)},   {"frame_locked", false}, {"metadata", json::array()}};
  for (const char* list : {"arrows", "cubes", "spheres", "cylinders", "lines", "triangles", "texts", "models"})
    e[list] = json::array();
  return e;
}

json line(int type, const json& points, const json& color, double thickness) {
  return {{"type", type},     {"pose", pose(0, 0, 0)}, {"thickness", thickness},  {"scale_invariant", false},
          {"points", points}, {"color", color},        {"colors", json::array()}, {"indices", json::array()}};
}
constexpr int kLineStrip = 0, kLineList = 2;

json scene(const json& entities, const json& deletions = json::array()) {
  return {{"deletions", deletions}, {"entities", entities}};
}

json world_scene(const World& w) {
  json obstacles = entity(0, "obstacles");
  const json grey = rgba(0.55, 0.55, 0.6, 0.8);
  for (const auto& b : w.boxes)
    obstacles["cubes"].push_back(
        {{"pose", pose((b.min[0] + b.max[0]) / 2, (b.min[1] + b.max[1]) / 2, (b.min[2] + b.max[2]) / 2)},
         {"size", xyz(b.max[0] - b.min[0], b.max[1] - b.min[1], b.max[2] - b.min[2])},
         {"color", grey}});
  for (const auto& c : w.cylinders)
    obstacles["cylinders"].push_back({{"pose", pose(c.x, c.y, (c.z0 + c.z1) / 2)},
                                      {"size", xyz(2 * c.radius, 2 * c.radius, c.z1 - c.z0)},
                                      {"bottom_scale", 1},
                                      {"top_scale", 1},
                                      {"color", grey}});
  json bounds = entity(0, "bounds");
  json edges = json::array();
  const Vec3 &lo = w.bounds_min, &hi = w.bounds_max;
  auto corner = [&](int i) { return xyz(i & 1 ? hi[0] : lo[0], i & 2 ? hi[1] : lo[1], i & 4 ? hi[2] : lo[2]); };
  for (int i = 0; i < 8; ++i)
    for (int bit : {1, 2, 4})
      if (!(i & bit)) edges.push_back(corner(i)), edges.push_back(corner(i | bit));
  bounds["lines"].push_back(line(kLineList, edges, rgba(0.3, 0.3, 0.3, 1), 0.02));
  json goal = entity(0, "goal");
  goal["spheres"].push_back({{"pose", pose(w.goal[0], w.goal[1], w.goal[2])},
                             {"size", xyz(0.5, 0.5, 0.5)},
                             {"color", rgba(0.1, 0.7, 0.2, 0.4)}});
  return scene({obstacles, bounds, goal});
}

void drone_messages(const Run& run, std::uint16_t channel, std::vector<Message>& out) {
  // Every state time, in order, with the drones recorded then.
  std::map<std::uint64_t, std::vector<std::pair<int, Vec3>>> frames;
  for (const auto& [id, track] : run.agents)
    for (std::size_t i = 0; i < track.t.size(); ++i) frames[to_ns(track.t[i])].emplace_back(id, track.p[i]);
  const double d = 2 * run.world.agent_radius;
  std::set<int> shown;
  for (const auto& [ns, drones] : frames) {
    json entities = json::array(), deletions = json::array();
    std::set<int> now;
    for (const auto& [id, p] : drones) {
      json e = entity(ns, "drone/" + std::to_string(id));
      e["spheres"].push_back({{"pose", pose(p[0], p[1], p[2])}, {"size", xyz(d, d, d)}, {"color", agent_color(id)}});
      e["texts"].push_back({{"pose", pose(p[0], p[1], p[2] + d)},
                            {"billboard", true},
                            {"font_size", 14},
                            {"scale_invariant", true},
                            {"color", rgba(0, 0, 0, 1)},
                            {"text", std::to_string(id)}});
      entities.push_back(std::move(e));
      now.insert(id);
    }
    for (int id : shown)
      if (!now.count(id))
        deletions.push_back({{"timestamp", stamp(ns)}, {"type", 0}, {"id", "drone/" + std::to_string(id)}});
    shown = std::move(now);
    out.push_back({channel, ns, scene(entities, deletions).dump()});
  }
}

void path_messages(const Run& run, std::uint16_t channel, std::vector<Message>& out) {
  // Second k holds the states with floor(t) = k, after the last point of second k - 1 so the strips join.
  std::map<long, json> seconds;  // k -> entities
  for (const auto& [id, track] : run.agents) {
    std::map<long, json> points;
    for (std::size_t i = 0; i < track.t.size(); ++i) {
      const long k = static_cast<long>(std::floor(track.t[i]));
      auto& strip = points[k];
      if (strip.is_null() && i > 0) strip.push_back(xyz(track.p[i - 1][0], track.p[i - 1][1], track.p[i - 1][2]));
      strip.push_back(xyz(track.p[i][0], track.p[i][1], track.p[i][2]));
    }
    for (auto& [k, strip] : points) {
      json e = entity(to_ns(k + 1.0), "path/" + std::to_string(id) + "/" + std::to_string(k));
      e["lines"].push_back(line(kLineStrip, strip, agent_color(id), 0.03));
      seconds[k].push_back(std::move(e));
    }
  }
  double end = 0;
  for (const auto& [id, track] : run.agents) end = std::max(end, track.t.back());
  for (auto& [k, entities] : seconds) out.push_back({channel, to_ns(std::min(k + 1.0, end)), scene(entities).dump()});
}

std::string base64(const std::string& bytes) {
  static const char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    std::uint32_t v = 0;
    for (std::size_t k = 0; k < 3; ++k) v = v << 8 | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0u);
    for (std::size_t k = 0; k < 4; ++k) out += k <= n ? kDigits[(v >> (18 - 6 * k)) & 63] : '=';
  }
  return out;
}

// Packed little-endian float32 x, y, z: the layout every point cloud reader understands.
json point_cloud(std::uint64_t ns, const MapRecord& m) {
  constexpr int kFloat32 = 7;
  std::string data;
  data.reserve(12 * m.points.size());
  for (const auto& p : m.points)
    for (double c : p) {
      const float f = static_cast<float>(c);
      std::uint32_t bits;
      std::memcpy(&bits, &f, 4);
      for (int b = 0; b < 4; ++b) data += static_cast<char>((bits >> (8 * b)) & 0xff);
    }
  json fields = json::array();
  for (int a = 0; a < 3; ++a)
    fields.push_back({{"name", std::string(1, char('x' + a))}, {"offset", 4 * a}, {"type", kFloat32}});
  return {{"timestamp", stamp(ns)}, {"frame_id", "world"}, {"pose", pose(0, 0, 0)},
          {"point_stride", 12},     {"fields", fields},    {"data", base64(data)}};
}

json object_schema(const std::string& title, const json& properties) {
  json required = json::array();
  for (const auto& [k, v] : properties.items()) required.push_back(k);
  return {{"title", title}, {"type", "object"}, {"properties", properties}, {"required", required}};
}

const json kNumber = {{"type", "number"}};
const json kNumberOrNull = {{"type", {"number", "null"}}};
const json kVector = object_schema("deformguide.Vector3", {{"x", kNumber}, {"y", kNumber}, {"z", kNumber}});

}  // namespace

void write_mcap(const Run& run, const FoxgloveSchemas& schemas, const std::string& path) {
  std::ofstream file(path, std::ios::binary);
  if (!file) throw std::runtime_error(path + ": cannot write");
  McapWriter mcap(file, "deformguide dg-report",
                  256 << 10);  // several chunks even for a short run: readers seek by chunk
  const auto scene_schema = mcap.add_schema("foxglove.SceneUpdate", "jsonschema", schemas.scene_update);
  const auto dvs_schema = mcap.add_schema(
      "deformguide.Dvs", "jsonschema",
      object_schema("deformguide.Dvs", {{"t", kNumber}, {"position", kVector}, {"r", kNumber}, {"alpha", kNumber}})
          .dump());
  const auto safety_schema =
      mcap.add_schema("deformguide.Safety", "jsonschema",
                      object_schema("deformguide.Safety", {{"t", kNumber},
                                                           {"e_dist", kNumberOrNull},
                                                           {"min_agent_distance", kNumberOrNull},
                                                           {"min_obstacle_clearance", kNumberOrNull},
                                                           {"agent_distance_limit", kNumber},
                                                           {"obstacle_clearance_limit", kNumber}})
                          .dump());
  const auto event_schema = mcap.add_schema(
      "deformguide.Event", "jsonschema",
      object_schema("deformguide.Event", {{"t", kNumber},
                                          {"id", {{"type", "integer"}}},
                                          {"kind", {{"type", "string"}, {"enum", {"join", "leave"}}}},
                                          {"agents", {{"type", "array"}, {"items", {{"type", "integer"}}}}},
                                          {"positions", {{"type", "array"}, {"items", kVector}}}})
          .dump());
  const auto world = mcap.add_channel(scene_schema, "/world", "json");
  const auto drones = mcap.add_channel(scene_schema, "/drones", "json");
  const auto paths = mcap.add_channel(scene_schema, "/paths", "json");
  const auto dvs = mcap.add_channel(dvs_schema, "/dvs", "json");
  const auto safety = mcap.add_channel(safety_schema, "/safety", "json");
  const auto events = mcap.add_channel(event_schema, "/events", "json");

  std::vector<Message> messages{{world, 0, world_scene(run.world).dump()}};
  drone_messages(run, drones, messages);
  path_messages(run, paths, messages);
  const auto& x = run.dvs.column("x");
  const auto &y = run.dvs.column("y"), &z = run.dvs.column("z");
  const auto &r = run.dvs.column("r"), &alpha = run.dvs.column("alpha");
  for (std::size_t i = 0; i < run.dvs.t.size(); ++i)
    messages.push_back(
        {dvs, to_ns(run.dvs.t[i]),
         json{{"t", run.dvs.t[i]}, {"position", xyz(x[i], y[i], z[i])}, {"r", r[i]}, {"alpha", alpha[i]}}.dump()});
  const auto& e_dist = run.safety.column("e_dist");
  const auto& agent_d = run.safety.column("min_agent_distance");
  const auto& clearance = run.safety.column("min_obstacle_clearance");
  for (std::size_t i = 0; i < run.safety.t.size(); ++i)
    messages.push_back({safety, to_ns(run.safety.t[i]),
                        json{{"t", run.safety.t[i]},
                             {"e_dist", e_dist[i]},
                             {"min_agent_distance", agent_d[i]},
                             {"min_obstacle_clearance", clearance[i]},
                             {"agent_distance_limit", 2 * run.world.agent_radius},
                             {"obstacle_clearance_limit", run.world.agent_radius}}
                            .dump()});
  for (const auto& e : run.events) {
    json positions = json::array();
    for (const auto& p : e.positions) positions.push_back(xyz(p[0], p[1], p[2]));
    messages.push_back(
        {events, to_ns(e.t),
         json{{"t", e.t}, {"id", e.id}, {"kind", e.kind}, {"agents", e.agents}, {"positions", positions}}.dump()});
  }
  if (!run.maps.empty()) {
    const auto cloud_schema = mcap.add_schema("foxglove.PointCloud", "jsonschema", schemas.point_cloud);
    const auto map = mcap.add_channel(cloud_schema, "/map", "json");
    for (const auto& m : run.maps) messages.push_back({map, to_ns(m.t), point_cloud(to_ns(m.t), m).dump()});
  }
  std::stable_sort(messages.begin(), messages.end(),
                   [](const Message& a, const Message& b) { return a.t_ns < b.t_ns; });
  for (const auto& m : messages) mcap.write(m.channel, m.t_ns, m.data);
  mcap.close();
  if (!file) throw std::runtime_error(path + ": cannot write");
}

}  // namespace dg::report
