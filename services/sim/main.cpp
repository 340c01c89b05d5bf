// dg-sim: the emulated world, vehicles and LiDAR (DESIGN §2).
#include <CLI/CLI.hpp>

#include "sim/sim_node.hpp"
#include "util/process.hpp"

int main(int argc, char** argv) {
  CLI::App app{"dg-sim: publishes dg/agent/odom and dg/agent/scan for every drone in the scenario's world"};
  dg::util::ProcessOptions process;
  dg::util::add_process_options(app, process);
  dg::sim_node::Options options;
  app.add_option("scenario", options.scenario, "scenario YAML (its world: section is simulated)")->required();
  app.add_option("--rays", options.lidar.rays, "LiDAR rays per scan (at most 2000)")->capture_default_str();
  app.add_option("--scan-rate", options.lidar.rate_hz, "LiDAR scans per second")->capture_default_str();
  app.add_option("--range-noise", options.lidar.range_noise, "range noise sigma, m")->capture_default_str();
  app.add_option("--odom-rate", options.odom_hz, "odometry samples per second")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  return dg::util::run_main("dg-sim", process, [&] { return dg::sim_node::run(options); });
}
