// dg-agent: the per-drone trajectory planner (paper III-D); one process may host several drones.
#include <CLI/CLI.hpp>

#include <optional>

#include "limits/limits.hpp"
#include "agent/agent_node.hpp"
#include "params/params.hpp"
#include "util/process.hpp"

int main(int argc, char** argv) {
  CLI::App app{"dg-agent: plans and publishes dg/agent/trajectory for each hosted drone"};
  dg::util::ProcessOptions process;
  dg::util::add_process_options(app, process);
  dg::agent_node::Options options;
  std::string params_file;
  dg::util::add_params_option(app, params_file);
  dg::util::add_drone_options(app, options.ids, "plans for");
  // The mission's vehicle: the only planner values not in the parameter file.
  double r_a = 0.2, v_max = 2.0, a_max = 7.0;
  std::optional<double> ground_z, ceiling_z, lead_s;
  app.add_option("--r-agent", r_a, "drone radius r_a, m")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--v-max", v_max, "speed limit, m/s")
      ->capture_default_str()
      ->check(CLI::PositiveNumber)
      ->check(CLI::Range(0.0, dg::limits::kMaxSpeed));
  app.add_option("--a-max", a_max, "acceleration limit, m/s^2")
      ->capture_default_str()
      ->check(CLI::PositiveNumber)
      ->check(CLI::Range(0.0, dg::limits::kMaxAcceleration));
  app.add_option("--ground-z", ground_z,
                 "height of a known flat ground, m: its returns stay out of the local map and plans keep above it "
                 "(default: the ground is mapped like any obstacle)");
  app.add_option("--ceiling-z", ceiling_z, "height plans keep below, m: the mission box's top (default: none)");
  app.add_option(
         "--lead", lead_s,
         "s (mission time) a plan starts ahead of now, instead of the parameter file's agent.lead_s: its "
         "solve and its way to the other drones and the vehicle must fit in it (dg-launch adds the link's delay)")
      ->check(CLI::PositiveNumber);
  if (const auto code = dg::util::parse_command_line(app, argc, argv)) return *code;
  if (options.ids.empty()) {
    std::fprintf(stderr, "dg-agent: give --id N or --ids A-B\n");
    return 2;
  }
  return dg::util::run_main("dg-agent", process, [&] {
    const dg::params::Params p = dg::params::load(dg::params::defaults(), params_file);
    options.agent = p.agent;
    options.agent.planner.swarm_margin += p.swarm_margin_between_processes;
    options.agent.planner.r_a = r_a;
    options.agent.planner.v_max = v_max;
    options.agent.planner.a_max = a_max;
    options.agent.ground_z = ground_z;
    options.agent.ceiling_z = ceiling_z;
    options.host = p.host;
    if (lead_s) options.host.lead_s = *lead_s;
    return dg::agent_node::run(options);
  });
}
