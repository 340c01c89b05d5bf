// dg-sim: the emulated world, vehicles and LiDAR (design.md §2).
#include <CLI/CLI.hpp>

#include "params/params.hpp"
#include "sim/sim_node.hpp"
#include "util/process.hpp"

int main(int argc, char** argv) {
  CLI::App app{"dg-sim: publishes dg/agent/odom and dg/agent/scan for every drone in the scenario's world"};
  dg::util::ProcessOptions process;
  dg::util::add_process_options(app, process);
  dg::sim_node::Options options;
  app.add_option("scenario", options.scenario, "scenario YAML (its world: section is simulated)")->required();
  dg::util::add_drone_options(app, options.ids, "simulates (default: every drone that joins)");
  std::string params_file;
  dg::util::add_params_option(app, params_file);
  app.add_option("--odom-rate", options.odom_hz, "odometry samples per second")->capture_default_str();
  std::string vehicle = "ideal";
  app.add_option("--vehicle", vehicle, "tracking model: ideal (exactly the trajectory) or second-order")
      ->check(CLI::IsMember({"ideal", "second-order"}))
      ->capture_default_str();
  double accel_noise = 0.0;
  app.add_option("--accel-noise", accel_noise, "second-order: white acceleration noise density, m/s^2/sqrt(Hz)")
      ->capture_default_str();
  if (const auto code = dg::util::parse_command_line(app, argc, argv)) return *code;
  return dg::util::run_main("dg-sim", process, [&] {
    const dg::params::Params p = dg::params::load(dg::params::defaults(), params_file);
    options.lidar = p.lidar;
    options.vehicle = p.vehicle;
    options.vehicle.model =
        vehicle == "ideal" ? dg::sim::VehicleParams::Model::Ideal : dg::sim::VehicleParams::Model::SecondOrder;
    options.vehicle.accel_noise = accel_noise;
    return dg::sim_node::run(options);
  });
}
