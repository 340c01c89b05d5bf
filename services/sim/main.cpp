// dg-sim: the emulated world, vehicles and LiDAR (design.md §2).
#include <CLI/CLI.hpp>

#include "sim/sim_node.hpp"
#include "util/process.hpp"

int main(int argc, char** argv) {
  CLI::App app{"dg-sim: publishes dg/agent/odom and dg/agent/scan for every drone in the scenario's world"};
  dg::util::ProcessOptions process;
  dg::util::add_process_options(app, process);
  dg::sim_node::Options options;
  app.add_option("scenario", options.scenario, "scenario YAML (its world: section is simulated)")->required();
  dg::util::add_drone_options(app, options.ids, "simulates (default: every drone that joins)");
  app.add_option("--rays", options.lidar.rays, "LiDAR rays per scan (at most 2000)")->capture_default_str();
  app.add_option("--scan-rate", options.lidar.rate_hz, "LiDAR scans per second")->capture_default_str();
  app.add_option("--range-noise", options.lidar.range_noise, "range noise sigma, m")->capture_default_str();
  app.add_option("--odom-rate", options.odom_hz, "odometry samples per second")->capture_default_str();
  std::string vehicle = "ideal";
  app.add_option("--vehicle", vehicle, "tracking model: ideal (exactly the trajectory) or second-order")
      ->check(CLI::IsMember({"ideal", "second-order"}))
      ->capture_default_str();
  dg::sim::VehicleParams& v = options.vehicle;
  app.add_option("--omega", v.omega, "second-order: natural frequency, rad/s")->capture_default_str();
  app.add_option("--zeta", v.zeta, "second-order: damping ratio")->capture_default_str();
  app.add_option("--lag", v.lag, "second-order: delay of the reference at the vehicle, s")->capture_default_str();
  app.add_option("--accel-noise", v.accel_noise, "second-order: white acceleration noise density, m/s^2/sqrt(Hz)")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  v.model = vehicle == "ideal" ? dg::sim::VehicleParams::Model::Ideal : dg::sim::VehicleParams::Model::SecondOrder;
  return dg::util::run_main("dg-sim", process, [&] { return dg::sim_node::run(options); });
}
