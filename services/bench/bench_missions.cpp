// dg-bench missions: every shipped scenario flown by the in-process runner (issue 7), one row each,
// with the targets beside the numbers: success with no collision, recovery no slower than
// the paper, the replan time of an agent (median, 20 agents: <= 5 ms), and for the large swarm the
// ratio of simulated to wall time (faster than real time). The same runs as `dg-run --inproc`.
// With --seeds each scenario flies once per seed (dg-run --seed), one row of the worst and the
// median over its runs: a number tuned on one seed shows here whether it holds on others.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "output.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "runner/mission.hpp"
#include "util/percentile.hpp"
#include "util/process.hpp"
#include "util/progress.hpp"

using namespace dg;

namespace {

// Paper V-A and V-D: seconds to recover after each event, in scenario order, and whether at the
// real-world flights' e_dist threshold (metrics::kRealWorldFormedError) or the simulations' (kFormedError).
struct PaperRecovery {
  std::vector<double> seconds;
  bool real_world;
};
const std::map<std::string, PaperRecovery> kPaperRecovery = {{"pentagram80-join-leave", {{6.0, 5.0, 7.0}, false}},
                                                             {"triangle3-join", {{3.0}, true}},
                                                             {"diamond4-leave", {{3.0}, true}}};

// "+1: 1.71 s" per event, in order.
std::string recoveries(const metrics::Summary& s) {
  std::string out;
  for (const auto& r : s.recovery) {
    char buf[48];
    if (r.seconds)
      std::snprintf(buf, sizeof buf, "%s%+d: %.2f s", out.empty() ? "" : ", ", r.n_after - r.n_before, *r.seconds);
    else
      std::snprintf(buf, sizeof buf, "%s%+d: never", out.empty() ? "" : ", ", r.n_after - r.n_before);
    out += buf;
  }
  return out.empty() ? "-" : out;
}

// "7.20/3.10" per event: seconds until the DVS scale came within 2 % of PAAS's r.
std::string scale_settling(const metrics::Summary& s) {
  std::string out;
  for (const auto& r : s.recovery) {
    char buf[24];
    std::snprintf(buf, sizeof buf, r.scale_seconds ? "%s%.2f" : "%snever", out.empty() ? "" : "/",
                  r.scale_seconds.value_or(0.0));
    out += buf;
  }
  return out.empty() ? "-" : out;
}

// Empty: the paper gives no number for this scenario.
std::optional<bool> recovery_met(const std::string& name, const metrics::Summary& s) {
  const auto it = kPaperRecovery.find(name);
  if (it == kPaperRecovery.end()) return std::nullopt;
  const PaperRecovery& paper = it->second;
  if (s.recovery.size() != paper.seconds.size()) return false;
  for (std::size_t i = 0; i < s.recovery.size(); ++i) {
    const metrics::Recovery& r = s.recovery[i];
    const std::optional<double>& seconds = paper.real_world ? r.real_world_seconds : r.seconds;
    if (!seconds || *seconds > paper.seconds[i]) return false;
  }
  return true;
}

// One row per run: the table without --seeds.
void print_run_header() {
  std::printf("%-24s %-7s %-9s %6s %7s %6s  %-38s %-8s %-16s %8s %8s\n", "scenario", "success", "collide", "clear",
              "spacing", "t_f", "recovery per event", "vs paper", "r within 2 %", "agent md", "sim/wall");
}

// Success with no collision, and every recovery no slower than the paper where it gives one.
bool met_targets(const std::string& name, const metrics::Summary& s) {
  return s.success && recovery_met(name, s).value_or(true);
}

void print_run(const std::string& name, const metrics::Summary& s) {
  const auto paper = recovery_met(name, s);
  const double agent_median = s.compute.count("agent") ? s.compute.at("agent").median_ms : 0.0;
  char t_f[16] = "-";
  if (s.t_f) std::snprintf(t_f, sizeof t_f, "%.2f", *s.t_f);
  std::printf("%-24s %-7s %4d/%-4d %6.3f %7.3f %6s  %-38s %-8s %-16s %8.2f %8.2f\n", name.c_str(),
              s.success ? "yes" : "NO", s.collisions.obstacle, s.collisions.agent, s.min_obstacle_clearance,
              s.min_agent_distance, t_f, recoveries(s).c_str(), paper ? verdict(*paper) : "-",
              scale_settling(s).c_str(), agent_median, s.sim_seconds / s.wall_seconds);
}

// One row per scenario over its runs: the table with --seeds.
void print_seeds_header() {
  std::printf("%-24s %5s %7s %-9s %6s %7s %7s %9s %9s %8s\n", "scenario", "runs", "success", "collide", "clear",
              "spacing", "t_f md", "recovery", "at 0.1", "vs paper");
}

// "4.31 s": the slowest recovery of any event in any run, as `seconds` measures it; "never" if one
// did not recover; "-" without events.
std::string slowest(const std::vector<metrics::Summary>& runs, std::optional<double> metrics::Recovery::*seconds) {
  double worst = 0.0;
  bool events = false;
  for (const metrics::Summary& s : runs)
    for (const auto& r : s.recovery) {
      events = true;
      if (!(r.*seconds)) return "never";
      worst = std::max(worst, *(r.*seconds));
    }
  char out[16] = "-";
  if (events) std::snprintf(out, sizeof out, "%.2f s", worst);
  return out;
}

void print_seeds(const std::string& name, const std::vector<metrics::Summary>& runs) {
  int successes = 0, obstacle = 0, agent = 0, met = 0;
  double clear = std::numeric_limits<double>::infinity(), spacing = clear;
  std::vector<double> t_f;
  for (const metrics::Summary& s : runs) {
    successes += s.success;
    obstacle += s.collisions.obstacle;
    agent += s.collisions.agent;
    clear = std::min(clear, s.min_obstacle_clearance);
    spacing = std::min(spacing, s.min_agent_distance);
    if (s.t_f) t_f.push_back(*s.t_f);
    met += recovery_met(name, s).value_or(false);
  }
  char median[16] = "-", vs_paper[16] = "-";
  if (!t_f.empty()) {
    std::sort(t_f.begin(), t_f.end());
    std::snprintf(median, sizeof median, "%.2f", util::nearest_rank(t_f, 0.5));
  }
  if (kPaperRecovery.count(name)) std::snprintf(vs_paper, sizeof vs_paper, "%d/%zu", met, runs.size());
  std::printf("%-24s %5zu %7d %4d/%-4d %6.3f %7.3f %7s %9s %9s %8s\n", name.c_str(), runs.size(), successes, obstacle,
              agent, clear, spacing, median, slowest(runs, &metrics::Recovery::seconds).c_str(),
              slowest(runs, &metrics::Recovery::real_world_seconds).c_str(), vs_paper);
}

}  // namespace

int bench_missions(int argc, char** argv) {
  CLI::App app{"dg-bench missions: the shipped scenarios in the in-process runner"};
  std::string dir = "deploy/scenarios", json_path;
  std::vector<std::string> names = {"triangle3-join",        "diamond4-leave", "diamond4-gap1.7",
                                    "frustum12-two-gaps",    "forest-random",  "heart20-join-leave",
                                    "pentagram80-join-leave"};
  app.add_option("--dir", dir, "scenario folder")->capture_default_str();
  app.add_option("--scenarios", names, "scenario names (files DIR/NAME.yaml)")->delimiter(',')->capture_default_str();
  app.add_option("--json", json_path, "write the metrics of every run here");
  std::optional<util::SeedRange> seeds;
  util::add_seeds_option(app, seeds, "fly each scenario once per seed (its noise seed, as dg-run --seed)");
  std::string params_file;
  util::add_params_option(app, params_file);
  std::optional<sim::Level> disturbance;
  params::add_disturbance_option(
      app, disturbance, std::string("each scenario's disturbance: key, else ") + sim::to_string(sim::kDefaultLevel));
  if (const auto code = dg::util::parse_command_line(app, argc, argv)) return *code;
  spdlog::set_level(spdlog::level::err);  // the table is the output; dg-run shows a run's log

  if (seeds) std::printf("each scenario flown once per seed %s\n", util::to_string(*seeds).c_str());
  seeds ? print_seeds_header() : print_run_header();
  nlohmann::json out = nlohmann::json::array();
  bool all = true;
  for (const std::string& name : names) {
    const auto scenario = scenario::load_scenario(dir + "/" + name + ".yaml");
    const util::SeedRange flown = seeds.value_or(util::SeedRange{scenario.seed, scenario.seed});
    std::vector<metrics::Summary> runs;
    for (std::uint64_t seed = flown.first;; ++seed) {
      runner::RunOptions options;
      options.params = params::load(scenario.params, params_file);
      options.seed = seed;
      options.disturbance = disturbance;
      util::ProgressBar bar(seeds ? name + " seed " + std::to_string(seed) : name);
      if (bar.drawing())
        options.progress = [&bar](const runner::Progress& p) {
          bar.update(p.t, p.time_limit, std::to_string(p.agents) + " agents");
        };
      runs.push_back(runner::run_mission(scenario, options));
      bar.finish();
      const metrics::Summary& s = runs.back();
      all = all && met_targets(name, s);
      if (!seeds) print_run(name, s);
      std::fflush(stdout);
      nlohmann::json j = metrics::to_json(s);
      j["scenario"] = name;
      j["seed"] = seed;
      j["agents_max"] = static_cast<int>(scenario.agents_at(0).size());
      out.push_back(j);
      if (seed == flown.last) break;  // not seed <= last: the last seed may be the largest there is
    }
    if (seeds) print_seeds(name, runs);
    std::fflush(stdout);
  }
  if (seeds)
    std::printf(
        "\nruns: one per seed. success: runs without a collision that reached the goal. collide: obstacle/agent\n"
        "collisions over all runs. clear / spacing: the least obstacle clearance / agent distance of any run (m;\n"
        "collision below 0.2 / 0.4). t_f md: median t_f over the runs formed at the goal. recovery: the slowest\n"
        "recovery (e_dist < 0.05) of any event in any run (never: one did not recover); at 0.1: the same until\n"
        "e_dist < 0.1, the paper's real-world threshold. vs paper: runs whose every recovery was no slower than\n"
        "the paper (pentagram 6.0/5.0/7.0 s at 0.05, the real-world join and leave 3 s at 0.1). %s\n",
        all ? "every run met its targets" : "some runs did NOT meet their targets");
  else
    std::printf(
        "\ncollide: obstacle/agent collisions. clear / spacing: min obstacle clearance / min agent distance (m;\n"
        "collision below 0.2 / 0.4). recovery: s from each event until e_dist < 0.05. vs paper: recovery no\n"
        "slower than the paper (pentagram 6.0/5.0/7.0 s at e_dist 0.05, the real-world join and leave 3 s at\n"
        "its threshold 0.1). r within 2 %%: s from each event until the DVS scale first came within\n"
        "2 %% of PAAS's r. agent md: median agent replan, ms (target <= 5 with 20 agents).\n"
        "sim/wall > 1: faster than real time. %s\n",
        all ? "all scenarios met their targets" : "some scenarios did NOT meet their targets");
  return write_json(json_path, out, "missions");
}
