#include "report/view.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

namespace dg::report {

namespace {

constexpr double kReplayPeriod = 0.1;      // s: 10 Hz
constexpr std::size_t kPlotPoints = 3000;  // per safety series

// Millimetres (and milliseconds) are all a page can show; fewer digits keep report.html small.
double round_to(double x, double step) { return std::isfinite(x) ? std::round(x / step) * step : x; }
double mm(double x) { return round_to(x, 1e-3); }

// Indices of samples at least kReplayPeriod apart, and the last.
std::vector<std::size_t> thin(const std::vector<double>& t) {
  std::vector<std::size_t> keep;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (keep.empty() || t[i] - t[keep.back()] >= kReplayPeriod - 1e-9 || i + 1 == t.size()) keep.push_back(i);
  return keep;
}

nlohmann::json vec(const Vec3& p) { return {mm(p[0]), mm(p[1]), mm(p[2])}; }

nlohmann::json world_json(const World& w) {
  nlohmann::json boxes = nlohmann::json::array(), cylinders = nlohmann::json::array();
  for (const auto& b : w.boxes) boxes.push_back({{"min", vec(b.min)}, {"max", vec(b.max)}});
  for (const auto& c : w.cylinders)
    cylinders.push_back({{"center", {mm(c.x), mm(c.y)}}, {"radius", mm(c.radius)}, {"z", {mm(c.z0), mm(c.z1)}}});
  return {{"bounds", {{"min", vec(w.bounds_min)}, {"max", vec(w.bounds_max)}}},
          {"boxes", boxes},
          {"cylinders", cylinders},
          {"goal", vec(w.goal)},
          {"agent_radius", w.agent_radius}};
}

// The last swarm map seen from above: one cell per column of occupied voxels. The lowest layer is
// left out: it is the ground wherever a LiDAR looked and would cover the obstacles' footprints.
nlohmann::json map_json(const Run& run) {
  if (run.maps.empty()) return nullptr;
  const MapRecord& m = run.maps.back();
  std::set<std::pair<long, long>> columns;
  for (const auto& p : m.points)
    if (p[2] > run.world.bounds_min[2] + m.resolution)
      columns.emplace(std::lround(std::floor(p[0] / m.resolution)), std::lround(std::floor(p[1] / m.resolution)));
  nlohmann::json cells = nlohmann::json::array();
  for (const auto& [i, j] : columns) cells.push_back({mm((i + 0.5) * m.resolution), mm((j + 0.5) * m.resolution)});
  return {{"t", m.t}, {"resolution", m.resolution}, {"cells", cells}};
}

// design.md §7: a collision is a centre closer than r_a to an obstacle, or 2 r_a to another agent.
nlohmann::json thresholds(double r) { return {{"obstacle_clearance", r}, {"agent_distance", 2 * r}}; }

nlohmann::json tracks_json(const std::map<int, Track>& agents) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& [id, track] : agents) {
    nlohmann::json t = nlohmann::json::array(), x = t, y = t, z = t;
    for (std::size_t i : thin(track.t)) {
      t.push_back(mm(track.t[i]));
      x.push_back(mm(track.p[i][0]));
      y.push_back(mm(track.p[i][1]));
      z.push_back(mm(track.p[i][2]));
    }
    out.push_back({{"id", id}, {"t", t}, {"x", x}, {"y", y}, {"z", z}});
  }
  return out;
}

nlohmann::json dvs_json(const Series& dvs) {
  nlohmann::json out = {{"t", nlohmann::json::array()}};
  for (const auto& c : dvs.columns) out[c] = nlohmann::json::array();
  for (std::size_t i : thin(dvs.t)) {
    out["t"].push_back(mm(dvs.t[i]));
    for (std::size_t c = 0; c < dvs.columns.size(); ++c)
      out[dvs.columns[c]].push_back(round_to(dvs.values[c][i], 1e-4));
  }
  return out;
}

// Worst of a bucket, ignoring the empty (non-finite) samples; NaN when all are.
double worst(const std::vector<double>& v, std::size_t from, std::size_t to, bool max) {
  double w = NAN;
  for (std::size_t i = from; i < to; ++i)
    if (std::isfinite(v[i])) w = std::isnan(w) ? v[i] : (max ? std::max(w, v[i]) : std::min(w, v[i]));
  return w;
}

nlohmann::json safety_json(const Series& s) {
  const std::size_t bucket = std::max<std::size_t>(1, (s.t.size() + kPlotPoints - 1) / kPlotPoints);
  nlohmann::json out = {{"t", nlohmann::json::array()}};
  for (const auto& c : s.columns) out[c] = nlohmann::json::array();
  for (std::size_t i = 0; i < s.t.size(); i += bucket) {
    const std::size_t end = std::min(s.t.size(), i + bucket);
    out["t"].push_back(round_to(s.t[i], 1e-3));
    for (std::size_t c = 0; c < s.columns.size(); ++c)
      out[s.columns[c]].push_back(round_to(worst(s.values[c], i, end, s.columns[c] == "e_dist"), 1e-5));
  }
  return out;
}

}  // namespace

nlohmann::json run_view(const Run& run, const std::string& title) {
  nlohmann::json events = nlohmann::json::array();
  for (const auto& e : run.events) {
    nlohmann::json positions = nlohmann::json::array();
    for (const auto& p : e.positions) positions.push_back(vec(p));
    events.push_back({{"t", e.t}, {"id", e.id}, {"kind", e.kind}, {"agents", e.agents}, {"positions", positions}});
  }
  nlohmann::json assignments = nlohmann::json::array();
  for (const auto& a : run.assignments) assignments.push_back({{"t", a.t}, {"seq", a.seq}, {"r", a.r}});
  const double r = run.world.agent_radius;
  return {{"kind", "run"},
          {"title", title},
          {"metrics", run.metrics},
          {"world", world_json(run.world)},
          {"map", map_json(run)},
          {"thresholds", thresholds(r)},
          {"agents", tracks_json(run.agents)},
          {"dvs", dvs_json(run.dvs)},
          {"safety", safety_json(run.safety)},
          {"events", events},
          {"assignments", assignments},
          {"params", run.params}};
}

nlohmann::json live_view(const World& world, const std::string& title) {
  const double r = world.agent_radius;
  return {{"kind", "live"}, {"title", title}, {"world", world_json(world)}, {"thresholds", thresholds(r)}};
}

namespace {

struct BenchKind {
  const char* name;
  std::vector<const char*> keys;  // every row has them
  std::vector<const char*> numbers;
};

// The record layouts of services/bench (gap, paas, scale) and of dg-latency (issue 9).
const std::vector<BenchKind> kBenches = {
    {"gap",
     {"method", "formation", "width", "trials", "success_rate", "t_f_mean", "t_f_std", "min_clearance",
      "min_agent_distance"},
     {"width", "trials", "success_rate"}},
    {"paas",
     {"shape", "n", "mean_ms", "max_ms", "min_spacing", "l_s", "inside", "energy", "energy_converged", "r"},
     {"n", "mean_ms", "max_ms"}},
    {"scale",
     {"agents", "world", "sim_s", "wall_per_sim_s", "replan_median_ms", "replan_p99_ms", "guidance_ms",
      "paas_ms_per_event", "swarm_evaluations_per_replan", "max_rss_mb", "collisions"},
     {"agents", "sim_s", "wall_per_sim_s", "replan_median_ms", "replan_p99_ms", "guidance_ms", "paas_ms_per_event",
      "swarm_evaluations_per_replan", "max_rss_mb"}},
    {"latency",
     {"points", "samples", "avg_ms", "min_ms", "max_ms", "p50_ms", "p99_ms"},
     {"points", "samples", "avg_ms", "min_ms", "max_ms", "p50_ms", "p99_ms"}},
};

}  // namespace

nlohmann::json bench_view(const std::string& path) {
  const auto rows = parse_json(read_file(path), path);
  if (!rows.is_array() || rows.empty() || !rows[0].is_object())
    throw InputError(path +
                     ": expected a non-empty JSON list of records (dg-bench gap|paas|scale --json, dg-latency --json)");
  const BenchKind* kind = nullptr;
  for (const auto& k : kBenches)
    if (std::all_of(k.keys.begin(), k.keys.end(), [&](const char* key) { return rows[0].contains(key); })) kind = &k;
  if (!kind)
    throw InputError(path +
                     ": not the JSON of dg-bench gap, paas or scale, or of dg-latency (its first record has none of "
                     "their key sets)");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string where = path + ", record " + std::to_string(i + 1);
    for (const char* key : kind->keys)
      if (!rows[i].is_object() || !rows[i].contains(key)) throw InputError(where + ": key '" + key + "' is missing");
    for (const char* key : kind->numbers)
      if (!rows[i][key].is_number()) throw InputError(where + ": key '" + key + "' must be a number");
  }
  return {{"kind", "bench"},
          {"bench", kind->name},
          {"title", std::filesystem::path(path).filename().string()},
          {"rows", rows}};
}

}  // namespace dg::report
