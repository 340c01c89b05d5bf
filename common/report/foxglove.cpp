#include "report/foxglove.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace dg::report::foxglove {

using nlohmann::json;

namespace {

json stamp(std::uint64_t ns) { return {{"sec", ns / 1'000'000'000}, {"nsec", ns % 1'000'000'000}}; }
json xyz(double x, double y, double z) { return {{"x", x}, {"y", y}, {"z", z}}; }
json xyz(const Vec3& p) { return xyz(p[0], p[1], p[2]); }
json pose(double x, double y, double z) {
  return {{"position", xyz(x, y, z)}, {"orientation", {{"x", 0}, {"y", 0}, {"z", 0}, {"w", 1}}}};
}
json rgba(double r, double g, double b, double a) { return {{"r", r}, {"g", g}, {"b", b}, {"a", a}}; }
json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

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

json scene(const json& entities, const json& deletions) { return {{"deletions", deletions}, {"entities", entities}}; }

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

json object_schema(const std::string& title, const json& properties) {
  json required = json::array();
  for (const auto& [k, v] : properties.items()) required.push_back(k);
  return {{"title", title}, {"type", "object"}, {"properties", properties}, {"required", required}};
}

const json kNumber = {{"type", "number"}};
const json kNumberOrNull = {{"type", {"number", "null"}}};
const json kVector = object_schema("deformguide.Vector3", {{"x", kNumber}, {"y", kNumber}, {"z", kNumber}});

}  // namespace

std::uint64_t to_ns(double t) { return static_cast<std::uint64_t>(std::llround(std::max(0.0, t) * 1e9)); }

std::vector<Channel> channels(const Schemas& schemas) {
  const std::string dvs =
      object_schema("deformguide.Dvs", {{"t", kNumber}, {"position", kVector}, {"r", kNumber}, {"alpha", kNumber}})
          .dump();
  const std::string safety = object_schema("deformguide.Safety", {{"t", kNumber},
                                                                  {"e_dist", kNumberOrNull},
                                                                  {"min_agent_distance", kNumberOrNull},
                                                                  {"min_obstacle_clearance", kNumberOrNull},
                                                                  {"agent_distance_limit", kNumber},
                                                                  {"obstacle_clearance_limit", kNumber}})
                                 .dump();
  const std::string event =
      object_schema("deformguide.Event", {{"t", kNumber},
                                          {"id", {{"type", "integer"}}},
                                          {"kind", {{"type", "string"}, {"enum", {"join", "leave"}}}},
                                          {"agents", {{"type", "array"}, {"items", {{"type", "integer"}}}}},
                                          {"positions", {{"type", "array"}, {"items", kVector}}}})
          .dump();
  return {{"/world", "foxglove.SceneUpdate", schemas.scene_update},
          {"/drones", "foxglove.SceneUpdate", schemas.scene_update},
          {"/paths", "foxglove.SceneUpdate", schemas.scene_update},
          {"/dvs", "deformguide.Dvs", dvs},
          {"/safety", "deformguide.Safety", safety},
          {"/events", "deformguide.Event", event},
          {"/map", "foxglove.PointCloud", schemas.point_cloud}};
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
  return scene({obstacles, bounds, goal}, json::array());
}

json drones_scene(std::uint64_t ns, const std::vector<std::pair<int, Vec3>>& drones, double agent_radius,
                  const std::set<int>& gone) {
  const double d = 2 * agent_radius;
  json entities = json::array(), deletions = json::array();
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
  }
  for (int id : gone)
    deletions.push_back({{"timestamp", stamp(ns)}, {"type", 0}, {"id", "drone/" + std::to_string(id)}});
  return scene(entities, deletions);
}

json path_entity(std::uint64_t ns, int id, long second, const std::vector<Vec3>& strip) {
  json points = json::array();
  for (const auto& p : strip) points.push_back(xyz(p));
  json e = entity(ns, "path/" + std::to_string(id) + "/" + std::to_string(second));
  e["lines"].push_back(line(kLineStrip, points, agent_color(id), 0.03));
  return e;
}

json scene(const json& entities) { return scene(entities, json::array()); }

json dvs_message(double t, const Vec3& position, double r, double alpha) {
  return {{"t", t}, {"position", xyz(position)}, {"r", r}, {"alpha", alpha}};
}

json safety_message(double t, double e_dist, double min_agent_distance, double min_obstacle_clearance,
                    double agent_radius) {
  return {{"t", t},
          {"e_dist", finite_or_null(e_dist)},
          {"min_agent_distance", finite_or_null(min_agent_distance)},
          {"min_obstacle_clearance", finite_or_null(min_obstacle_clearance)},
          {"agent_distance_limit", 2 * agent_radius},
          {"obstacle_clearance_limit", agent_radius}};
}

json event_message(const Event& e) {
  json positions = json::array();
  for (const auto& p : e.positions) positions.push_back(xyz(p));
  return {{"t", e.t}, {"id", e.id}, {"kind", e.kind}, {"agents", e.agents}, {"positions", positions}};
}

// Packed little-endian float32 x, y, z: the layout every point cloud reader understands.
json point_cloud(std::uint64_t ns, const std::vector<Vec3>& points) {
  constexpr int kFloat32 = 7;
  std::string data;
  data.reserve(12 * points.size());
  for (const auto& p : points)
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

}  // namespace dg::report::foxglove
