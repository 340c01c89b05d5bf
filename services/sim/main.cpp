// dg-sim: the emulated world, vehicles and LiDAR (design.md §2).
#include <CLI/CLI.hpp>

#include <string>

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
  std::optional<dg::sim::Level> level;
  dg::params::add_disturbance_option(
      app, level, std::string(dg::sim::to_string(dg::sim::kDefaultLevel)) + "; dg-launch passes the scenario's");
  std::string vehicle;
  app.add_option("--vehicle", vehicle,
                 "tracking model over the level's: ideal (exactly the trajectory) or second-order (default: the "
                 "level's)")
      ->check(CLI::IsMember({"ideal", "second-order"}));
  std::optional<double> accel_noise;
  app.add_option("--accel-noise", accel_noise,
                 "second-order: white acceleration noise density, m/s^2/sqrt(Hz), over the level's (default: the "
                 "level's)")
      ->check(CLI::NonNegativeNumber);
  double r_a = 0.2, a_max = 7.0;
  app.add_option("--r-agent", r_a, "drone radius r_a the safety filter keeps, m")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--a-max", a_max, "acceleration limit, m/s^2 (the filter brakes at safety.brake_fraction of it)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_flag("--px4", options.px4,
               "fly each drone by an emulated PX4 over its uXRCE-DDS topics (rt/px4_<id>/fmu/..., for dg-px4) "
               "instead of dg/agent/trajectory and dg/agent/odom; it stands in for PX4 SITL (docs/px4.md)");
  bool no_filter = false;
  app.add_flag("--no-safety-filter", no_filter,
               "fly every plan unfiltered (default: the last-line filter on every second-order vehicle, as dg-run)");
  if (const auto code = dg::util::parse_command_line(app, argc, argv)) return *code;
  return dg::util::run_main("dg-sim", process, [&] {
    const dg::params::Params p = dg::params::load(dg::params::defaults(), params_file);
    options.lidar = p.lidar;
    options.unheard_restart_s = 2.0 * p.host.unheard_restart_s;
    options.autopilot = p.px4_autopilot;
    options.flight = dg::sim::flight(p.vehicle, p.level(level.value_or(dg::sim::kDefaultLevel)),
                                     vehicle.empty() ? std::nullopt : dg::sim::parse_model(vehicle), accel_noise);
    if (!no_filter) options.filter = p.guard(options.flight, r_a, a_max);
    return dg::sim_node::run(options);
  });
}
