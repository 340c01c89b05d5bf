#include "report/run_folder.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

namespace dg::report {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

[[noreturn]] void fail(const std::string& where, const std::string& why) { throw InputError(where + ": " + why); }

const nlohmann::json& key(const nlohmann::json& obj, const char* name, const std::string& where) {
  if (!obj.is_object()) fail(where, "expected a JSON object");
  const auto it = obj.find(name);
  if (it == obj.end()) fail(where, std::string("key '") + name + "' is missing");
  return *it;
}

double number(const nlohmann::json& obj, const char* name, const std::string& where) {
  const auto& v = key(obj, name, where);
  if (!v.is_number()) fail(where, std::string("key '") + name + "' must be a number");
  return v.get<double>();
}

// metrics.json writes non-finite numbers and absent values as null.
void number_or_null(const nlohmann::json& obj, const char* name, const std::string& where) {
  const auto& v = key(obj, name, where);
  if (!v.is_number() && !v.is_null()) fail(where, std::string("key '") + name + "' must be a number or null");
}

Vec3 as_vec3(const nlohmann::json& v, const std::string& what, const std::string& where) {
  if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number())
    fail(where, what + " must be [x, y, z]");
  return {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
}

Vec3 vec3(const nlohmann::json& obj, const char* name, const std::string& where) {
  return as_vec3(key(obj, name, where), std::string("key '") + name + "'", where);
}

std::string path_in(const std::string& dir, const char* name) { return (std::filesystem::path(dir) / name).string(); }

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  std::string field;
  while (std::getline(in, field, ',')) out.push_back(field);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

double parse_field(const std::string& text, const std::string& where, const std::string& column) {
  if (text.empty()) return kNaN;  // how the recording writes a non-finite value
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size()) fail(where, "column '" + column + "': '" + text + "' is not a number");
  return v;
}

// Rows of a CSV with exactly this header, as numbers.
std::vector<std::vector<double>> read_csv(const std::string& path, const std::vector<std::string>& header) {
  std::istringstream in(read_file(path));
  std::string line;
  std::string expected;
  for (const auto& h : header) expected += (expected.empty() ? "" : ",") + h;
  if (!std::getline(in, line)) fail(path, "empty, expected the header '" + expected + "'");
  if (split(line) != header) fail(path + ":1", "header is '" + line + "', expected '" + expected + "'");
  std::vector<std::vector<double>> rows;
  for (int n = 2; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    const std::string where = path + ":" + std::to_string(n);
    const auto fields = split(line);
    if (fields.size() != header.size())
      fail(where, "expected " + std::to_string(header.size()) + " fields, got " + std::to_string(fields.size()));
    std::vector<double> row;
    for (std::size_t i = 0; i < fields.size(); ++i) row.push_back(parse_field(fields[i], where, header[i]));
    if (!std::isfinite(row[0])) fail(where, "column 't' is empty");
    rows.push_back(std::move(row));
  }
  return rows;
}

Series read_series(const std::string& path, const std::vector<std::string>& columns) {
  std::vector<std::string> header{"t"};
  header.insert(header.end(), columns.begin(), columns.end());
  Series s;
  s.columns = columns;
  s.values.resize(columns.size());
  for (const auto& row : read_csv(path, header)) {
    s.t.push_back(row[0]);
    for (std::size_t i = 0; i < columns.size(); ++i) s.values[i].push_back(row[i + 1]);
  }
  return s;
}

std::map<int, Track> read_states(const std::string& path) {
  std::map<int, Track> agents;
  const auto rows = read_csv(path, {"t", "agent", "x", "y", "z", "vx", "vy", "vz"});
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& r = rows[i];
    const std::string where = path + ":" + std::to_string(i + 2);
    if (!(r[1] >= 0) || r[1] != std::floor(r[1])) fail(where, "column 'agent' must be an id >= 0");
    if (!std::isfinite(r[2]) || !std::isfinite(r[3]) || !std::isfinite(r[4])) fail(where, "position is not finite");
    Track& track = agents[static_cast<int>(r[1])];
    track.t.push_back(r[0]);
    track.p.push_back({r[2], r[3], r[4]});
  }
  if (agents.empty()) fail(path, "no states: nothing flew");
  return agents;
}

// Each non-empty line of a JSONL file, parsed, with its "file:line" for messages.
template <class F>
void for_each_jsonl(const std::string& path, F&& f) {
  std::istringstream in(read_file(path));
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    const std::string where = path + ":" + std::to_string(n);
    f(parse_json(line, where), where);
  }
}

std::vector<Event> read_events(const std::string& path) {
  std::vector<Event> events;
  for_each_jsonl(path, [&](const nlohmann::json& j, const std::string& where) {
    Event e;
    e.t = number(j, "t", where);
    // Event ids are 64-bit (util::unique_event_id): a double would round them.
    const auto& id = key(j, "id", where);
    if (!id.is_number_unsigned()) fail(where, "key 'id' must be a non-negative integer");
    e.id = id.get<std::uint64_t>();
    const auto& kind = key(j, "kind", where);
    if (kind != "join" && kind != "leave") fail(where, "key 'kind' must be \"join\" or \"leave\"");
    e.kind = kind.get<std::string>();
    const auto& agents = key(j, "agents", where);
    if (!agents.is_array()) fail(where, "key 'agents' must be an array of ids");
    for (const auto& a : agents) {
      if (!a.is_number_integer()) fail(where, "key 'agents' must be an array of ids");
      e.agents.push_back(a.get<int>());
    }
    const auto& positions = key(j, "positions", where);
    if (!positions.is_array()) fail(where, "key 'positions' must be an array");
    for (const auto& p : positions) e.positions.push_back(as_vec3(p, "each of 'positions'", where));
    events.push_back(std::move(e));
  });
  return events;
}

std::vector<AssignmentRecord> read_assignments(const std::string& path) {
  std::vector<AssignmentRecord> out;
  for_each_jsonl(path, [&](const nlohmann::json& j, const std::string& where) {
    if (!key(j, "slots", where).is_array()) fail(where, "key 'slots' must be an array");
    out.push_back({number(j, "t", where), static_cast<long>(number(j, "seq", where)), number(j, "r", where)});
  });
  return out;
}

std::vector<MapRecord> read_maps(const std::string& path) {
  std::vector<MapRecord> out;
  if (!std::filesystem::exists(path)) return out;
  for_each_jsonl(path, [&](const nlohmann::json& j, const std::string& where) {
    MapRecord m;
    m.t = number(j, "t", where);
    m.resolution = number(j, "resolution", where);
    if (!(m.resolution > 0)) fail(where, "key 'resolution' must be > 0");
    const auto& points = key(j, "points", where);
    if (!points.is_array()) fail(where, "key 'points' must be an array of [x, y, z]");
    m.points.reserve(points.size());
    for (const auto& p : points) m.points.push_back(as_vec3(p, "each of 'points'", where));
    out.push_back(std::move(m));
  });
  return out;
}

// The keys the report and the export read, so that a wrong file fails here and not in the browser.
nlohmann::json read_metrics(const std::string& path) {
  auto j = parse_json(read_file(path), path);
  if (!key(j, "success", path).is_boolean()) fail(path, "key 'success' must be true or false");
  const auto& collisions = key(j, "collisions", path);
  number(collisions, "obstacle", path + ", collisions");
  number(collisions, "agent", path + ", collisions");
  for (const char* k : {"min_obstacle_clearance", "min_agent_distance", "t_f", "e_dist_final"})
    number_or_null(j, k, path);
  for (const char* k : {"sim_seconds", "wall_seconds"}) number(j, k, path);
  const auto& recovery = key(j, "recovery", path);
  if (!recovery.is_array()) fail(path, "key 'recovery' must be an array");
  for (const auto& r : recovery) {
    number(r, "t", path + ", recovery");
    if (!key(r, "kind", path + ", recovery").is_string()) fail(path + ", recovery", "key 'kind' must be a string");
    number_or_null(r, "seconds", path + ", recovery");
  }
  // null unless the run's vehicles flew the last-line filter.
  if (j.contains("safety_filter") && !j["safety_filter"].is_null())
    for (const char* k : {"calls", "activations", "max_correction"})
      number(j["safety_filter"], k, path + ", safety_filter");
  const auto& compute = key(j, "compute", path);
  if (!compute.is_object()) fail(path, "key 'compute' must be an object");
  for (const auto& [name, c] : compute.items())
    for (const char* k : {"mean_ms", "median_ms", "p99_ms", "max_ms"}) number(c, k, path + ", compute." + name);
  return j;
}

World read_world(const std::string& path) { return parse_world(parse_json(read_file(path), path), path); }

}  // namespace

World parse_world(const nlohmann::json& j, const std::string& path) {
  World w;
  const auto& bounds = key(j, "bounds", path);
  w.bounds_min = vec3(bounds, "min", path + ", bounds");
  w.bounds_max = vec3(bounds, "max", path + ", bounds");
  for (const auto* list : {"boxes", "cylinders"})
    if (!key(j, list, path).is_array()) fail(path, std::string("key '") + list + "' must be an array");
  for (const auto& b : j["boxes"])
    w.boxes.push_back({vec3(b, "min", path + ", boxes"), vec3(b, "max", path + ", boxes")});
  for (const auto& c : j["cylinders"]) {
    const std::string where = path + ", cylinders";
    const auto& center = key(c, "center", where);
    const auto& z = key(c, "z", where);
    if (!center.is_array() || center.size() != 2 || !center[0].is_number() || !center[1].is_number())
      fail(where, "key 'center' must be [x, y]");
    if (!z.is_array() || z.size() != 2 || !z[0].is_number() || !z[1].is_number())
      fail(where, "key 'z' must be [z0, z1]");
    w.cylinders.push_back({center[0].get<double>(), center[1].get<double>(), number(c, "radius", where),
                           z[0].get<double>(), z[1].get<double>()});
  }
  w.goal = vec3(j, "goal", path);
  w.agent_radius = number(j, "agent_radius", path);
  if (!(w.agent_radius > 0)) fail(path, "key 'agent_radius' must be > 0");
  return w;
}

const std::vector<double>& Series::column(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return values[i];
  throw std::out_of_range("no column " + name);
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, std::filesystem::exists(path) ? "cannot read" : "missing");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

nlohmann::json parse_json(const std::string& text, const std::string& where) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    fail(where, std::string("not valid JSON (") + e.what() + ")");
  }
}

Run read_run(const std::string& dir) {
  if (!std::filesystem::is_directory(dir)) fail(dir, "not a run folder (no such directory)");
  Run run;
  run.dir = dir;
  // metrics.json first: it is written last, so without it the run did not finish and the rest may be cut.
  const std::string metrics = path_in(dir, "metrics.json");
  if (!std::filesystem::exists(metrics))
    fail(metrics, "missing: the run did not finish (metrics.json is written last)");
  run.metrics = read_metrics(metrics);
  const std::string world = path_in(dir, "world.json");
  if (!std::filesystem::exists(world))
    fail(world, "missing: the obstacles are not in this folder (dg-record writes them only with --scenario)");
  run.world = read_world(world);
  run.agents = read_states(path_in(dir, "states.csv"));
  run.dvs = read_series(path_in(dir, "dvs.csv"), {"x", "y", "z", "r", "alpha"});
  run.safety = read_series(path_in(dir, "safety.csv"), {"e_dist", "min_agent_distance", "min_obstacle_clearance"});
  run.events = read_events(path_in(dir, "events.jsonl"));
  run.assignments = read_assignments(path_in(dir, "assignments.jsonl"));
  run.maps = read_maps(path_in(dir, "map.jsonl"));
  if (const std::string params = path_in(dir, "params.yaml"); std::filesystem::exists(params))
    run.params = read_file(params);
  return run;
}

}  // namespace dg::report
