// dg-bench map: the agent's local ESDF update, OctoMap insertion of forwarded clouds and the load
// of dg-mapper with 10 outline agents (issue 5). All clouds come from the simulated LiDAR flying a
// gap-wall-and-forest world, cut by the same FoV forwarding as dg-agent; producing them is not timed.
// Each step is timed twice: CPU time of the thread (what the step costs, the number judged against
// its target) and elapsed time (the same on an idle core, more when other processes share it).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <nlohmann/json.hpp>

#include "output.hpp"
#include <string>
#include <vector>

#include "map/cloud_filter.hpp"
#include "map/local_map.hpp"
#include "map/mapper.hpp"
#include "params/params.hpp"
#include "planner/agent.hpp"
#include "sim/lidar.hpp"
#include "util/process.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using Eigen::Vector3d;

constexpr double kEsdfTargetMs = 10.0;      // 10 x 10 x 4 m at 0.1 m after a 2000-point scan
constexpr double kInsert500TargetMs = 8.0;  // one 500-point cloud into the OctoMap
constexpr double kCpuShareTarget = 1.0;     // 10 agents x 500 points x 10 Hz within one core
constexpr double kSpeed = 2.0;              // m/s, v_max of the paper's gap benchmark
constexpr double kScanPeriod = 0.1;         // s, LiDAR and forwarding at 10 Hz
constexpr double kPublishPeriod = 0.5;      // s, dg/map/occupancy at 2 Hz

// 40 x 20 x 4 m: a 2 m gap wall at x = 0 and a forest on both sides of the 5 m corridor.
dg::sim::World bench_world() {
  dg::sim::World w(Eigen::AlignedBox3d(Vector3d(-20, -10, 0), Vector3d(20, 10, 4)));
  w.add(dg::sim::GapWall{0.0, 2.0, 0.4, 0.0});
  for (const double y : {-6.0, 6.0}) {
    dg::sim::Forest f;
    f.seed = y > 0 ? 1 : 2;
    f.count = 25;
    f.radius_min = 0.15;
    f.radius_max = 0.35;
    f.region_min = {-19.0, y - 3.5};
    f.region_max = {19.0, y + 3.5};
    f.min_gap = 1.0;
    w.add(f);
  }
  return w;
}

struct Summary {
  double mean = 0, p95 = 0, max = 0;
};

struct Timing {
  Summary cpu, wall;  // ms
};

Summary summarize(std::vector<double> v) {
  Summary s;
  if (v.empty()) return s;
  for (double x : v) s.mean += x / double(v.size());
  std::sort(v.begin(), v.end());
  s.p95 = v[std::min(v.size() - 1, std::size_t(0.95 * double(v.size())))];
  s.max = v.back();
  return s;
}

double cpu_seconds(clockid_t clock) {
  timespec t{};
  clock_gettime(clock, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

// Times calls of fn, thread CPU and elapsed, in ms.
class Timer {
 public:
  template <class F>
  void time(F&& fn) {
    const double c0 = cpu_seconds(CLOCK_THREAD_CPUTIME_ID);
    const auto w0 = Clock::now();
    fn();
    wall_.push_back(std::chrono::duration<double, std::milli>(Clock::now() - w0).count());
    cpu_.push_back(1e3 * (cpu_seconds(CLOCK_THREAD_CPUTIME_ID) - c0));
  }
  Timing result() const { return {summarize(cpu_), summarize(wall_)}; }
  std::size_t count() const { return cpu_.size(); }

 private:
  std::vector<double> cpu_, wall_;
};

struct Cloud {
  Vector3d origin;
  dg::map::Points points;
};

// Ten outline agents in two rows of five (0.4 m apart across; the rear row 1 m behind and 0.5 m
// higher) fly along the corridor from x = -15 at 2 m/s; every 0.1 s each scans and forwards its FoV
// cloud if its rate limiter admits it, as dg-agent does.
std::vector<Cloud> formation_clouds(const dg::sim::World& world, double seconds, int rays,
                                    const dg::map::FovParams& fov) {
  struct Agent {
    Vector3d offset;
    dg::sim::Lidar lidar;
    dg::map::CloudRateLimiter limiter;
  };
  std::vector<Agent> agents;
  for (int i = 0; i < 10; ++i) {
    dg::sim::LidarParams p = dg::params::defaults().lidar;
    p.rays = rays;
    p.seed = std::uint64_t(100 + i);
    agents.push_back({Vector3d(-1.0 * (i / 5), 0.4 * (i % 5 - 2), 1.5 + 0.5 * (i / 5)), dg::sim::Lidar(p),
                      dg::map::CloudRateLimiter()});
  }
  std::vector<Cloud> out;
  for (int k = 0; k * kScanPeriod < seconds; ++k) {
    const double t = k * kScanPeriod;
    for (auto& a : agents) {
      const Vector3d pos = a.offset + Vector3d(-15.0 + kSpeed * t, 0, 0);
      const auto scan = a.lidar.scan(world, pos, Eigen::Quaterniond::Identity());
      auto cloud = dg::map::select_fov_cloud(scan.points, pos, {1, 0, 0}, fov);
      if (a.limiter.admit(std::int64_t(k) * 100'000'000, cloud.size())) out.push_back({pos, std::move(cloud)});
    }
  }
  return out;
}

struct MapperRun {
  Timing insert;
  double mean_points = 0, cpu_share = 0;
  std::size_t clouds = 0, map_bytes = 0;
};

// Inserts the clouds in order, as dg-mapper receives them, and serializes at 2 Hz. The CPU share
// counts the process's CPU time (all threads) over the simulated time the clouds span.
MapperRun run_mapper(const dg::sim::World& world, const std::vector<Cloud>& clouds, double seconds) {
  dg::map::Mapper mapper(dg::map::MapperParams{world.bounds()});
  Timer timer;
  MapperRun run;
  const std::size_t per_publish = std::size_t(double(clouds.size()) * kPublishPeriod / seconds);
  const double cpu0 = cpu_seconds(CLOCK_PROCESS_CPUTIME_ID);
  for (std::size_t i = 0; i < clouds.size(); ++i) {
    timer.time([&] { mapper.insert(clouds[i].origin, clouds[i].points); });
    run.mean_points += double(clouds[i].points.size()) / double(clouds.size());
    if (per_publish && (i + 1) % per_publish == 0) run.map_bytes = mapper.serialize().size();
  }
  run.cpu_share = (cpu_seconds(CLOCK_PROCESS_CPUTIME_ID) - cpu0) / seconds;
  run.insert = timer.result();
  run.clouds = clouds.size();
  return run;
}

struct EsdfRun {
  Timing update, edt;
  double mean_points = 0;
  std::size_t scans = 0;
};

// One agent flies the corridor; each 2000-point scan goes into its rolling local map (window
// recentre, ray casting, EDT). The EDT alone is timed again on the same occupancy.
EsdfRun run_esdf(const dg::sim::World& world, double seconds) {
  dg::sim::LidarParams p = dg::params::defaults().lidar;
  p.rays = 3200;  // about 2000 returns: rays above the trees and the wall find nothing
  dg::sim::Lidar lidar(p);
  dg::map::LocalMap map(dg::params::defaults().agent.map);
  dg::map::DistanceField field;
  std::vector<std::uint8_t> occupied;
  Timer update, edt;
  EsdfRun run;
  for (int k = 0; k * kScanPeriod < seconds; ++k) {
    const Vector3d pos(-15.0 + kSpeed * k * kScanPeriod, 0.0, 1.5);
    auto scan = lidar.scan(world, pos, Eigen::Quaterniond::Identity());
    scan.points.resize(std::min(scan.points.size(), dg::map::kMaxCloudPoints));
    update.time([&] {
      map.insert(scan.origin, scan.points);
      map.field();  // brought up to date lazily: the update a planner waits for
    });
    run.mean_points += double(scan.points.size());
    const auto& g = map.grid();
    occupied.resize(std::size_t(g.cells()));
    for (int z = 0; z < g.size.z(); ++z)
      for (int y = 0; y < g.size.y(); ++y)
        for (int x = 0; x < g.size.x(); ++x)
          occupied[std::size_t(g.index({x, y, z}))] =
              map.occupancy(g.center({x, y, z})) == dg::map::Occupancy::occupied;
    edt.time([&] { field.compute(g, occupied, map.params().max_distance); });
  }
  run.scans = update.count();
  run.mean_points /= double(run.scans);
  run.update = update.result();
  run.edt = edt.result();
  return run;
}

// One agent over open ground at 1.5 m, as in the pentagram: each 2000-ray scan into its local map
// and the field brought up to date, with the ground mapped like an obstacle or taken as a plane
// (planner::AgentParams::ground_z).
Timing run_open_ground(double seconds, bool ground_plane) {
  const dg::sim::World world(Eigen::AlignedBox3d(Vector3d(-20, -20, 0), Vector3d(40, 20, 5)));
  dg::sim::Lidar lidar(dg::params::defaults().lidar);
  dg::planner::AgentParams params = dg::params::defaults().agent;
  params.planner.r_a = 0.2;  // the mission's: a 0.2 m drone at 2 m/s, 7 m/s^2
  params.planner.v_max = 2.0;
  params.planner.a_max = 7.0;
  if (ground_plane) params.ground_z = world.ground_z();
  dg::planner::Agent agent(0, params);
  Timer timer;
  for (int k = 0; k * kScanPeriod < seconds; ++k) {
    const Vector3d pos(-15.0 + kSpeed * k * kScanPeriod, 0.0, 1.5);
    const auto scan = lidar.scan(world, pos, Eigen::Quaterniond::Identity());
    timer.time([&] {
      agent.sense(0, scan.origin, scan.points, {kSpeed, 0, 0}, false);
      agent.local_map().field();
    });
  }
  return timer.result();
}

void row(const char* what, const Timing& t, const char* target, const char* met) {
  std::printf("%-38s %8.2f %8.2f %8.2f %8.2f %8.2f   %-10s %s\n", what, t.cpu.mean, t.cpu.p95, t.wall.mean, t.wall.p95,
              t.wall.max, target, met);
}

nlohmann::ordered_json to_json(const Timing& t) {
  const auto s = [](const Summary& x) {
    return nlohmann::ordered_json{{"mean", x.mean}, {"p95", x.p95}, {"max", x.max}};
  };
  return {{"cpu_ms", s(t.cpu)}, {"wall_ms", s(t.wall)}};
}

}  // namespace

int bench_map(int argc, char** argv) {
  CLI::App app{"local ESDF, OctoMap insert and mapper load (issue 5)", "dg-bench map"};
  std::string json_path;
  double seconds = 10.0;
  app.add_option("--json", json_path, "write the results as JSON to this file");
  app.add_option("--seconds", seconds, "simulated flight time per measurement, s")->check(CLI::Range(1.0, 60.0));
  if (const auto code = dg::util::parse_command_line(app, argc, argv)) return *code;

  const dg::sim::World world = bench_world();
  const EsdfRun esdf = run_esdf(world, seconds);
  // Forwarded clouds from a MID360-like density: 500 points at 10 Hz (paper V-E) and the 2000-point
  // maximum, which the rate limiter then passes at 5 Hz.
  dg::map::FovParams fov = dg::params::defaults().agent.fov;  // 120°, 7 m horizon, 0.2 m voxels, 500 points
  const MapperRun m500 = run_mapper(world, formation_clouds(world, seconds, 8000, fov), seconds);
  fov.max_points = 2000;
  fov.voxel = 0.1;
  const MapperRun m2000 = run_mapper(world, formation_clouds(world, seconds, 20000, fov), seconds);

  const Timing ground_mapped = run_open_ground(seconds, false), ground_plane = run_open_ground(seconds, true);
  const bool esdf_met = esdf.update.cpu.mean <= kEsdfTargetMs;
  const bool insert_met = m500.insert.cpu.mean <= kInsert500TargetMs;
  const bool share_met = m500.cpu_share <= kCpuShareTarget;
  std::printf("dg-bench map: %.0f s simulated flights at %.0f m/s through a gap wall and a forest\n", seconds, kSpeed);
  std::printf("%-38s %8s %8s %8s %8s %8s   %-10s %s\n", "ms", "cpu mean", "cpu p95", "wall", "wall p95", "wall max",
              "target", "");
  row("local ESDF update, 2000-point scan", esdf.update, "<= 10", verdict(esdf_met));
  row("  of which the EDT", esdf.edt, "", "");
  row("open ground: update, ground mapped", ground_mapped, "", "");
  row("open ground: update, ground a plane", ground_plane, "", "");
  row("OctoMap insert, 500-point cloud", m500.insert, "<= 8", verdict(insert_met));
  row("OctoMap insert, 2000-point cloud", m2000.insert, "-", "");
  std::printf("%-38s %8.3f %44s   %-10s %s\n", "mapper CPU share, 10 agents (cores)", m500.cpu_share, "", "<= 1",
              verdict(share_met));
  std::printf("\nlocal map 10 x 10 x 4 m at 0.1 m: %zu scans of %.0f points on average\n", esdf.scans,
              esdf.mean_points);
  std::printf(
      "mapper at 0.2 m: %zu clouds of %.0f points on average (10 agents at 10 Hz) and %zu of %.0f "
      "(at 5 Hz); published map %zu bytes\n",
      m500.clouds, m500.mean_points, m2000.clouds, m2000.mean_points, m500.map_bytes);

  const nlohmann::ordered_json out = {
      {"esdf_update_ms", esdf.update.cpu.mean},
      {"octomap_insert_500_ms", m500.insert.cpu.mean},
      {"octomap_insert_2000_ms", m2000.insert.cpu.mean},
      {"mapper_cpu_share_10_agents", m500.cpu_share},
      {"targets",
       {{"esdf_update_ms_max", kEsdfTargetMs},
        {"octomap_insert_500_ms_max", kInsert500TargetMs},
        {"mapper_cpu_share_10_agents_max", kCpuShareTarget},
        {"all_met", esdf_met && insert_met && share_met}}},
      {"details",
       {{"note", "top-level times are thread CPU means; wall times beside them in details"},
        {"simulated_seconds", seconds},
        {"esdf_update", to_json(esdf.update)},
        {"edt", to_json(esdf.edt)},
        {"open_ground_update_ground_mapped", to_json(ground_mapped)},
        {"open_ground_update_ground_plane", to_json(ground_plane)},
        {"esdf_scans", esdf.scans},
        {"esdf_scan_points_mean", esdf.mean_points},
        {"octomap_insert_500", to_json(m500.insert)},
        {"octomap_insert_2000", to_json(m2000.insert)},
        {"clouds_500", m500.clouds},
        {"clouds_2000", m2000.clouds},
        {"cloud_points_mean_500", m500.mean_points},
        {"cloud_points_mean_2000", m2000.mean_points},
        {"map_bytes", m500.map_bytes}}}};
  return write_json(json_path, out, "map");
}
