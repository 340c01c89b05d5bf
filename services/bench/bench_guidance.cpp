// dg-bench guidance: wall time of one DVS guidance cycle (primitive search + 5-D MINCO optimization,
// issue 6) in closed loop at 5 Hz, from 7 m before a gap wall to the goal 7 m past it, and the same
// flight in free space. The formation starts 3.5 m wide (diamond4 for 4 slots, the hexagon
// otherwise) and the gap is 2.4 m, as in the gap benchmark. PAAS packs larger counts exactly
// at l_s, where no stretch keeps the spacing and r may not grow past the assignment's, so for 20
// and 100 slots the start width is 1.5x the PAAS width, the gap the PAAS width + 0.9 m and start and
// goal 2x the PAAS width from the wall: each flight must deform. Each cycle plans from the state the previous plan
// reached 0.2 s later, so warm starts and hysteresis work as in dg-guidance. Also reports whether the flight got there
// and what it flew (slot clearance and spacing, contour-point speed and acceleration).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "output.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "formation/paas.hpp"
#include "guidance/guidance.hpp"
#include "params/params.hpp"
#include "sim/world.hpp"
#include "util/process.hpp"

using namespace dg;

namespace {

using Clock = std::chrono::steady_clock;
constexpr std::int64_t kCycleNs = 200'000'000;  // 5 Hz
constexpr double kCycle = 0.2, kVmax = 2.0, kAmax = 7.0, kWidth = 3.5, kGap = 2.4, kDistance = 7.0, kGapMargin = 0.9;
const std::map<int, double> kTargetMedianMs = {{20, 20.0}, {100, 50.0}};

struct Case {
  int slots = 0;
  std::string world;
  std::vector<double> cycle_ms;
  bool reached = false;
  int holds = 0;
  guidance::PlanCheck flown{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(), 0, 0,
                            std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  double l_s = 0;

  double percentile(double q) const {
    std::vector<double> v = cycle_ms;
    const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(q * (v.size() - 1) + 0.5));
    std::nth_element(v.begin(), v.begin() + k, v.end());
    return v[k];
  }
};

struct Scenario {
  formation::Assignment assignment;
  double gap, distance;  // gap width; start and goal distance from the wall
};

Scenario scenario_for(int n) {
  std::vector<int> ids(n);
  std::vector<Eigen::Vector3d> at;
  for (int i = 0; i < n; ++i) {
    ids[i] = i;
    at.emplace_back(-kDistance, 0.3 * i, 1.5);
  }
  Scenario s{formation::solve_paas(formation::builtin_shape(n == 4 ? "diamond4" : "hexagon"), ids, at), kGap,
             kDistance};
  formation::Assignment& a = s.assignment;
  const double paas_width = a.r / formation::scale_for_width(a, 1.0);  // y-extent at the PAAS r
  if (n <= 7) {
    a.r = std::max(a.r, formation::scale_for_width(a, kWidth));
  } else {
    a.r = formation::scale_for_width(a, 1.5 * paas_width);
    s.gap = paas_width + kGapMargin;
    s.distance = 2.0 * paas_width;
  }
  return s;
}

Case run(int n, bool gap, int max_cycles) {
  Case c;
  c.slots = n;
  c.world = gap ? "gap" : "free";
  const Scenario s = scenario_for(n);
  const formation::Assignment& a = s.assignment;
  c.l_s = a.l_s;
  sim::World world(Eigen::AlignedBox3d(Eigen::Vector3d(-40, -20, 0), Eigen::Vector3d(40, 20, 4)));
  world.add(sim::GapWall{0.0, s.gap, 0.4, 0.0});
  const guidance::WorldEnvironment env(world);
  guidance::Guidance planner(params::defaults().guidance);
  guidance::GuidanceInput in;
  in.assignment = &a;
  in.goal = Eigen::Vector3d(s.distance, 0.0, 1.5);
  in.v_max = kVmax;
  in.a_max = kAmax;
  in.env = gap ? &env : nullptr;
  in.state.col(0) = guidance::Dvs{{-s.distance, 0.0, 1.5}, a.r, 1.0}.to_vector();
  for (int cycle = 0; cycle < max_cycles; ++cycle) {
    in.start_ns = cycle * kCycleNs;
    const auto start = Clock::now();
    const guidance::DvsPlan plan = planner.plan(in);
    c.cycle_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
    c.holds += plan.status != guidance::PlanStatus::Ok;
    const guidance::PlanCheck f = guidance::check_plan(plan.trajectory, a, in.env, 0.02, kCycle);
    c.flown = c.flown.worst(f);
    in.state = guidance::state_at(plan.trajectory, in.start_ns + kCycleNs);
    if ((in.state.col(0).head<3>() - in.goal).norm() < 0.05 && in.state.col(1).norm() < 0.05) {
      c.reached = true;
      break;
    }
  }
  return c;
}

}  // namespace

int bench_guidance(int argc, char** argv) {
  CLI::App app{
      "DVS search + optimization cycle time (issue 6). 4 and 7 slots: formation 3.5 m wide, 2.4 m gap, "
      "start and goal 7 m from the wall. 20 and 100 slots (PAAS packs them at l_s, leaving no room to "
      "stretch): 1.5x the PAAS width, gap = PAAS width + 0.9 m, start and goal 2x the PAAS width away."};
  std::string json_path;
  int max_cycles = 250;
  app.add_option("--json", json_path, "write the results as JSON to this file");
  app.add_option("--cycles", max_cycles, "most planning cycles per flight")->check(CLI::PositiveNumber);
  if (const auto code = dg::util::parse_command_line(app, argc, argv)) return *code;

  const double clearance = params::defaults().guidance.r_agent + params::defaults().guidance.margin;
  std::printf(
      "DVS guidance cycle (search + optimization), closed loop at 5 Hz through a gap wall and in free space\n"
      "(4, 7 slots: %.1f m wide, %.1f m gap, 14 m flight; 20, 100: see --help); flown: slot clearance\n"
      "(>= %.2f m), spacing (>= l_s = 0.6 m), contour speed and acceleration (<= 1.02 x %.1f, %.1f)\n",
      kWidth, kGap, clearance, kVmax, kAmax);
  std::printf("%6s %5s %7s %11s %9s %8s %6s %10s %10s %7s %7s  %s\n", "slots", "world", "cycles", "median ms", "p99 ms",
              "reached", "holds", "clearance", "spacing", "max v", "max a", "target (median)");
  nlohmann::json out;
  bool all_met = true;
  for (int n : {4, 7, 20, 100})
    for (bool gap : {true, false}) {
      const Case c = run(n, gap, max_cycles);
      const double median = c.percentile(0.5), p99 = c.percentile(0.99);
      std::printf("%6d %5s %7zu %11.2f %9.2f %8s %6d %10.3f %10.3f %7.3f %7.3f", n, c.world.c_str(), c.cycle_ms.size(),
                  median, p99, c.reached ? "yes" : "NO", c.holds, c.flown.min_clearance, c.flown.min_spacing,
                  c.flown.max_speed, c.flown.max_acc);
      const auto target = kTargetMedianMs.find(n);
      if (target != kTargetMedianMs.end()) {
        all_met = all_met && median <= target->second;
        std::printf("  <= %.0f ms: %s", target->second, verdict(median <= target->second));
      }
      std::printf("\n");
      out["guidance"].push_back({{"slots", n},
                                 {"world", c.world},
                                 {"cycle_median_ms", median},
                                 {"cycle_p99_ms", p99},
                                 {"cycles", c.cycle_ms.size()},
                                 {"reached", c.reached},
                                 {"holds", c.holds},
                                 {"min_clearance", c.flown.min_clearance},
                                 {"min_spacing", c.flown.min_spacing},
                                 {"l_s", c.l_s},
                                 {"max_speed", c.flown.max_speed},
                                 {"max_acc", c.flown.max_acc}});
    }
  out["targets"] = {{"median_ms_max", {{"20", 20.0}, {"100", 50.0}}}, {"met", all_met}};
  return write_json(json_path, out, "guidance");
}
