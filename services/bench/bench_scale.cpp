// dg-bench scale: how the cost of the swarm grows with the number of drones (issue 34). Per size, a
// generated mission in the in-process runner: a pentagram of N drones from a start grid toward a goal
// in free space (or through a sparse forest), flown for a short stretch of mission time, with one
// LEAVE half-way so that PAAS has an event to answer. Each size runs in a fresh child process (this
// binary again), because the peak resident memory of a process is the largest it ever needed.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "limits/limits.hpp"
#include "output.hpp"
#include "runner/mission.hpp"
#include "util/process.hpp"

using namespace dg;

namespace {

constexpr double kRadius = 0.2, kVMax = 2.0, kAMax = 7.0;  // m, m/s, m/s^2: the shipped scenarios'
constexpr double kGrid = 1.5;                              // m between start positions: well over l_s = 0.6 m
constexpr double kHeight = 2.0;                            // m, start and goal
constexpr double kAhead = 60.0;       // m from the start grid's centre to the goal: still on the way at the end
constexpr double kTreeArea = 40.0;    // m^2 of forest per tree: a sparse forest, gaps of several metres
constexpr double kLeaveShare = 0.05;  // of the drones, leaving half-way

scenario::Scenario scale_scenario(int n, bool forest, double sim_seconds) {
  const int columns = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  const double side = (columns - 1) * kGrid;  // of the start grid, m
  const double margin = 10.0;
  sim::World world(Eigen::AlignedBox3d(Eigen::Vector3d(-side / 2 - margin, -side / 2 - margin, 0.0),
                                       Eigen::Vector3d(kAhead + side / 2 + margin, side / 2 + margin, 5.0)));
  if (forest) {
    // From just past the start grid to short of the goal, across the whole width of the swarm.
    sim::Forest f;
    f.seed = 1;
    f.region_min = Eigen::Vector2d(side / 2 + 3.0, -side / 2 - margin / 2);
    f.region_max = Eigen::Vector2d(kAhead - 3.0, side / 2 + margin / 2);
    const Eigen::Vector2d extent = f.region_max - f.region_min;
    f.count = std::min(limits::kMaxObstacles, static_cast<int>(extent.prod() / kTreeArea));
    f.radius_min = 0.15;
    f.radius_max = 0.3;
    f.min_gap = 2.0;
    world.add(f);
  }
  scenario::Scenario sc{"scale" + std::to_string(n) + (forest ? "-forest" : ""),
                        "",
                        1,
                        1.0,
                        scenario::AgentSpec{std::min(n, limits::kMaxEventAgents), kRadius, kVMax, kAMax},
                        {},
                        formation::load_shape("pentagram"),
                        scenario::kDefaultSafetyFactor,
                        0.0,  // PAAS's smallest safe scale
                        std::move(world),
                        Eigen::Vector3d(kAhead, 0.0, kHeight),
                        {},
                        sim_seconds,
                        params::defaults()};
  // One event names at most kMaxEventAgents drones, the start JOIN too: the rest join at once after it.
  std::uint64_t event_id = 0;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d at((i % columns) * kGrid - side / 2, (i / columns) * kGrid - side / 2, kHeight);
    if (i < sc.agents.count) {
      sc.start.push_back(at);
      continue;
    }
    if (i % limits::kMaxEventAgents == 0)
      sc.events.push_back({0.0, formation::SwarmEvent{
                                    ++event_id, formation::SwarmEvent::Kind::Join, {}, {}, scenario::kReasonScenario}});
    sc.events.back().event.agents.push_back(i);
    sc.events.back().event.positions.push_back(at);
  }
  formation::SwarmEvent leave{++event_id, formation::SwarmEvent::Kind::Leave, {}, {}, scenario::kReasonScenario};
  const int leavers = std::max(1, static_cast<int>(kLeaveShare * n));
  for (int k = 0; k < leavers; ++k) leave.agents.push_back(k * n / leavers);  // spread over the grid
  sc.events.push_back({sim_seconds / 2, std::move(leave)});
  return sc;
}

double max_rss_mb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

// One size in this process: the record the parent prints.
nlohmann::json fly(int n, bool forest, double sim_seconds) {
  const scenario::Scenario sc = scale_scenario(n, forest, sim_seconds);
  runner::RunOptions options;
  std::uint64_t replans = 0, evaluations = 0;
  options.replanned = [&](const planner::PlanResult& r) {
    ++replans;
    evaluations += r.swarm_evaluations;
  };
  const metrics::Summary s = runner::run_mission(sc, options);
  if (replans == 0) throw std::runtime_error("no drone flew: the mission did not start");
  const auto stat = [&](const char* component) {
    const auto it = s.compute.find(component);
    return it == s.compute.end() ? metrics::ComputeStats{} : it->second;
  };
  const metrics::ComputeStats agent = stat("agent"), guidance = stat("guidance"), paas = stat("paas");
  nlohmann::json j;
  j["agents"] = n;
  j["world"] = forest ? "forest" : "free";
  j["sim_s"] = s.sim_seconds;
  j["wall_s"] = s.wall_seconds;
  j["wall_per_sim_s"] = s.wall_seconds / s.sim_seconds;
  j["replans"] = replans;
  j["replan_median_ms"] = agent.median_ms;
  j["replan_p99_ms"] = agent.p99_ms;
  j["guidance_ms"] = guidance.median_ms;
  j["paas_ms_per_event"] = paas.mean_ms;  // the start (with its joins) and the LEAVE
  j["paas_events"] = paas.calls;
  j["swarm_evaluations_per_replan"] = replans ? static_cast<double>(evaluations) / static_cast<double>(replans) : 0.0;
  j["max_rss_mb"] = max_rss_mb();
  j["collisions"] = {{"agent", s.collisions.agent}, {"obstacle", s.collisions.obstacle}};
  j["min_agent_distance"] = s.min_agent_distance;
  return j;
}

// The median replan at `n` drones over that at 100: the target is <= 1.5 at n = 1000.
const nlohmann::json* record_of(const nlohmann::json& records, int n) {
  for (const auto& r : records)
    if (r.contains("agents") && r["agents"] == n) return &r;
  return nullptr;
}

}  // namespace

// The ms columns against the drones on log-log axes, in text: a cost that grows as n^k is a line of
// slope k (a decade up per decade across), one that stays flat a row of its letter.
void print_log_log(const nlohmann::json& rows) {
  struct Series {
    const char* key;
    char mark;
  };
  const Series series[] = {
      {"replan_median_ms", 'r'}, {"replan_p99_ms", 'p'}, {"guidance_ms", 'g'}, {"paas_ms_per_event", 'a'}};
  constexpr int kRowsPerDecade = 4, kColumnsPerDecade = 16;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double x_lo = kInf, x_hi = -kInf, y_lo = kInf, y_hi = -kInf;
  for (const auto& r : rows) {
    x_lo = std::min(x_lo, std::log10(r["agents"].get<double>()));
    x_hi = std::max(x_hi, std::log10(r["agents"].get<double>()));
    for (const Series& s : series)
      if (const double v = r[s.key].get<double>(); v > 0.0) {
        y_lo = std::min(y_lo, std::floor(std::log10(v)));
        y_hi = std::max(y_hi, std::ceil(std::log10(v)));
      }
  }
  if (!(x_hi > x_lo) || !(y_hi >= y_lo)) return;
  const int height = static_cast<int>(y_hi - y_lo) * kRowsPerDecade + 1;
  const int width = static_cast<int>(std::lround((x_hi - x_lo) * kColumnsPerDecade)) + 1;
  std::vector<std::string> grid(height, std::string(width, ' '));
  const auto column_of = [&](const nlohmann::json& r) {
    return static_cast<int>(std::lround((std::log10(r["agents"].get<double>()) - x_lo) * kColumnsPerDecade));
  };
  for (const auto& r : rows) {
    const int column = column_of(r);
    for (const Series& s : series)
      if (const double v = r[s.key].get<double>(); v > 0.0) {
        char& cell = grid[std::lround((y_hi - std::log10(v)) * kRowsPerDecade)][column];
        cell = cell == ' ' ? s.mark : '*';
      }
  }
  std::printf(
      "\nms against drones, log-log: r replan median, p replan p99, g guidance cycle, a PAAS per event, * two at "
      "once\n");
  for (int row = 0; row < height; ++row) {
    if (row % kRowsPerDecade == 0)
      std::printf("%9g |%s\n", std::pow(10.0, y_hi - row / kRowsPerDecade), grid[row].c_str());
    else
      std::printf("%9s |%s\n", "", grid[row].c_str());
  }
  std::string axis(width, '-'), labels(width + 8, ' ');
  for (const auto& r : rows) {
    const int column = column_of(r);
    axis[column] = '+';
    const std::string n = std::to_string(r["agents"].get<int>());
    labels.replace(column, n.size(), n);
  }
  std::printf("%9s +%s\n%9s  %s drones\n", "", axis.c_str(), "", labels.c_str());
}

int bench_scale(int argc, char** argv) {
  CLI::App app{"dg-bench scale: cost against the number of drones, one generated mission per size"};
  std::vector<int> sizes = {10, 30, 100, 300, 1000};
  std::string world = "free", json_path, child_json;
  double sim_seconds = 6.0;
  app.add_option("--agents", sizes, "swarm sizes")
      ->delimiter(',')
      ->check(CLI::Range(1, limits::kMaxAgents))
      ->capture_default_str();
  app.add_option("--world", world, "free: open space; forest: a sparse forest between start and goal")
      ->check(CLI::IsMember({"free", "forest"}))
      ->capture_default_str();
  app.add_option("--sim-seconds", sim_seconds, "mission seconds flown per size")
      ->check(CLI::Range(1.0, limits::kMaxMissionTime))
      ->capture_default_str();
  app.add_option("--json", json_path, "write one record per size here");
  // The parent runs each size as `dg-bench scale --agents N ... --child-json FILE`.
  app.add_option("--child-json", child_json)->group("");
  if (const auto code = util::parse_command_line(app, argc, argv)) return *code;
  spdlog::set_level(spdlog::level::err);  // the table is the output
  const bool forest = world == "forest";
  if (!child_json.empty()) {
    try {
      return write_json(child_json, fly(sizes.front(), forest, sim_seconds), "scale");
    } catch (const std::exception& e) {
      std::fprintf(stderr, "dg-bench scale: %d drones: %s\n", sizes.front(), e.what());
      return 1;
    }
  }

  std::printf("%6s %-6s %6s %9s %8s %8s %9s %9s %12s %8s %7s\n", "agents", "world", "sim s", "wall/sim", "replan md",
              "p99", "guidance", "paas/evt", "swarm evals", "RSS MB", "collide");
  nlohmann::json out = nlohmann::json::array();
  const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
  int code = 0;
  for (const int n : sizes) {
    const std::string file = (std::filesystem::temp_directory_path() /
                              ("dg-bench-scale-" + std::to_string(getpid()) + "-" + std::to_string(n) + ".json"))
                                 .string();
    char seconds[32];
    std::snprintf(seconds, sizeof seconds, "%g", sim_seconds);
    const int rc = util::run_command({self, "scale", "--agents", std::to_string(n), "--world", world, "--sim-seconds",
                                      seconds, "--child-json", file},
                                     true);
    std::ifstream in(file);
    nlohmann::json r;
    if (rc != 0 || !(in >> r)) {
      std::printf("%6d %-6s failed (exit %d)\n", n, world.c_str(), rc);
      code = 1;
      continue;
    }
    std::filesystem::remove(file);
    std::printf("%6d %-6s %6.1f %9.2f %8.2f %8.2f %9.2f %9.2f %12.0f %8.0f %3d/%-3d\n", n, world.c_str(),
                r["sim_s"].get<double>(), r["wall_per_sim_s"].get<double>(), r["replan_median_ms"].get<double>(),
                r["replan_p99_ms"].get<double>(), r["guidance_ms"].get<double>(), r["paas_ms_per_event"].get<double>(),
                r["swarm_evaluations_per_replan"].get<double>(), r["max_rss_mb"].get<double>(),
                r["collisions"]["agent"].get<int>(), r["collisions"]["obstacle"].get<int>());
    std::fflush(stdout);
    out.push_back(std::move(r));
  }
  std::printf(
      "\nwall/sim: wall seconds per mission second. replan md / p99: agent replan, ms. guidance: median DVS\n"
      "cycle, ms. paas/evt: mean PAAS time per event (the start, one LEAVE half-way), ms. swarm evals: positions\n"
      "of other drones' plans the swarm term computed, per replan. RSS: peak resident memory of the size's\n"
      "process. collide: agent/obstacle collisions.\n");
  const nlohmann::json* at100 = record_of(out, 100);
  const nlohmann::json* at1000 = record_of(out, 1000);
  if (at100 && at1000) {
    const double ratio = (*at1000)["replan_median_ms"].get<double>() / (*at100)["replan_median_ms"].get<double>();
    std::printf("replan median at 1000 / at 100: %.2f (target <= 1.5: %s)\n", ratio, verdict(ratio <= 1.5));
  }
  if (at1000) {
    const double share = 1.0 / (*at1000)["wall_per_sim_s"].get<double>();
    const bool clean = (*at1000)["collisions"]["agent"] == 0 && (*at1000)["collisions"]["obstacle"] == 0;
    std::printf("1000 drones: %.3f x real time, %s (target >= 0.1 x with no collision: %s)\n", share,
                clean ? "no collision" : "COLLISIONS", verdict(share >= 0.1 && clean));
  }
  if (out.size() > 1) print_log_log(out);
  return std::max(code, write_json(json_path, out, "scale"));
}
