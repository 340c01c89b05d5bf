// dg-run: one scenario, every service in this process on a lockstep clock (design.md §2, §7).
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <fstream>
#include <iostream>

#include "limits/limits.hpp"
#include "runner/mission.hpp"
#include "util/process.hpp"
#include "util/progress.hpp"
#include "util/yaml.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "dg-run: flies a scenario in one process, deterministically, and prints the metrics of design.md §7 as JSON"};
  dg::util::ProcessOptions process;
  dg::util::add_process_options(app, process);
  std::string file, json, vehicle;
  bool inproc = false;
  std::uint64_t seed = 0;
  dg::runner::RunOptions options;
  std::string params_file;
  bool print_params = false;
  dg::util::add_params_option(app, params_file);
  app.add_flag("--print-params", print_params, "print the parameters this run would fly (YAML) and exit");
  app.add_option("scenario", file, "scenario YAML (design.md §6.2)")->required();
  app.add_flag("--inproc", inproc, "compose every service in this process (the only mode; dg-launch runs processes)");
  app.add_option("--json", json, "also write the metrics to this file");
  app.add_option("--out", options.out_dir, "keep the run in this folder (states, DVS, events, assignments, metrics)");
  auto* seed_opt =
      app.add_option("--seed", seed, "seed of the LiDARs' noise and the disturbance (default: the scenario's)");
  dg::params::add_disturbance_option(
      app, options.disturbance,
      std::string("the scenario's disturbance: key, else ") + dg::sim::to_string(dg::sim::kDefaultLevel));
  app.add_flag(
      "--no-safety-filter", [&](std::int64_t) { options.safety_filter = false; },
      "fly without the last-line filter between the plans and the vehicles (design.md §4.6)");
  app.add_option("--vehicle", vehicle,
                 "ideal | second-order tracking of the planned trajectories, over the level's (default: the level's)")
      ->check(CLI::IsMember({"ideal", "second-order"}));
  app.add_option("--accel-noise", options.accel_noise,
                 "second-order: white acceleration noise density, m/s^2/sqrt(Hz), over the level's (default: the "
                 "level's)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--late-replans", options.late_replans,
                 "stress: the probability that a drone misses a replan, per drone and cycle, as behind a late host")
      ->check(CLI::Range(0.0, 0.999))
      ->capture_default_str();
  app.add_option("--threads", options.threads, "drones sense and plan on this many threads (0: one per core)")
      ->check(CLI::Range(0, dg::limits::kMaxThreads))
      ->capture_default_str();
  if (const auto code = dg::util::parse_command_line(app, argc, argv)) return *code;
  if (!inproc && !print_params) {
    std::fprintf(stderr, "dg-run: give --inproc (dg-launch flies a scenario between processes)\n");
    return 2;
  }
  if (*seed_opt) options.seed = seed;
  if (!vehicle.empty()) options.vehicle = dg::sim::parse_model(vehicle);

  return dg::util::run_main("dg-run", process, [&] {
    try {
      const auto scenario = dg::scenario::load_scenario(file);
      options.params = dg::params::load(scenario.params, params_file);
      if (print_params) {
        std::cout << dg::params::to_yaml(*options.params);
        return 0;
      }
      dg::util::ProgressBar bar(scenario.name);
      if (bar.drawing())
        options.progress = [&bar](const dg::runner::Progress& p) {
          char detail[96];
          std::snprintf(detail, sizeof detail, "t %.0f/%.0f s  agents %d  e_dist %.3f  wall %.0f s", p.t, p.time_limit,
                        p.agents, p.e_dist, p.wall_seconds);
          bar.update(p.t, p.time_limit, detail);
        };
      const auto summary = dg::runner::run_mission(scenario, options);
      bar.finish();
      const std::string text = dg::metrics::to_json(summary).dump(2);
      std::cout << text << std::endl;
      if (!json.empty() && !(std::ofstream(json) << text << '\n')) {
        spdlog::error("cannot write {}", json);
        return 2;
      }
      spdlog::info("{}: {} in {:.1f} s simulated, {:.1f} s wall", scenario.name, summary.success ? "success" : "FAILED",
                   summary.sim_seconds, summary.wall_seconds);
      return summary.success ? 0 : 1;
    } catch (const dg::util::ConfigError& e) {
      spdlog::error("{}", e.what());
      return 2;
    }
  });
}
