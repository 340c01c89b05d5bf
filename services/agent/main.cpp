// dg-agent: the per-drone trajectory planner (paper III-D); one process may host several drones.
#include <CLI/CLI.hpp>

#include "agent/agent_node.hpp"
#include "util/process.hpp"

int main(int argc, char** argv) {
  CLI::App app{"dg-agent: plans and publishes dg/agent/trajectory for each hosted drone at 5 Hz"};
  dg::util::ProcessOptions process;
  dg::util::add_process_options(app, process);
  dg::agent_node::Options options;
  options.agent.planner.swarm_margin = 0.3;
  options.host = {5.0, 0.05, 1.0, 1.0, 10};
  dg::util::add_drone_options(app, options.ids, "plans for");
  app.add_option("--r-agent", options.agent.planner.r_a, "drone radius r_a, m")->capture_default_str();
  app.add_option("--v-max", options.agent.planner.v_max, "speed limit, m/s")->capture_default_str();
  app.add_option("--a-max", options.agent.planner.a_max, "acceleration limit, m/s^2")->capture_default_str();
  app.add_option("--ground-z", options.agent.ground_z,
                 "height of a known flat ground, m: its returns stay out of the local map and plans keep above it "
                 "(default: the ground is mapped like any obstacle)");
  app.add_option("--swarm-margin", options.agent.planner.swarm_margin,
                 "m beyond 2 r_a the plans aim to keep from the other drones' plans")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--rate", options.host.rate_hz, "replans per second")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--lead", options.host.lead_s,
                 "s (mission time) a plan starts ahead of now: its solve and its way to the other drones and "
                 "the vehicle must fit in it")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  if (options.ids.empty()) {
    std::fprintf(stderr, "dg-agent: give --id N or --ids A-B\n");
    return 2;
  }
  return dg::util::run_main("dg-agent", process, [&] { return dg::agent_node::run(options); });
}
