// dg-px4: a drone's bridge to its PX4 over uXRCE-DDS (docs/px4.md).
#include <CLI/CLI.hpp>

#include <map>

#include "params/params.hpp"
#include "px4/px4_node.hpp"
#include "util/process.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "dg-px4: flies a drone's plan through its PX4 (offboard over uXRCE-DDS) and publishes its odometry on "
      "dg/agent/odom"};
  dg::util::ProcessOptions process;
  dg::util::add_process_options(app, process);
  dg::px4_node::Options options;
  dg::util::add_drone_options(app, options.ids, "bridges to their PX4s (on a drone: its own, --id)");
  std::string params_file;
  dg::util::add_params_option(app, params_file);
  app.add_option("--system-id", options.system_id, "PX4's MAV_SYS_ID, the commands' target_system (default: id + 1)")
      ->check(CLI::Range(1, 255));
  app.add_option("--px4-namespace", options.ns_pattern,
                 "PX4's UXRCE_DDS_NS: its topics are rt/NS/fmu/...; {id} is the drone's id, \"\" none")
      ->capture_default_str();
  app.add_option("--rate", options.rate_hz, "setpoints and heartbeats per second (mission time)")
      ->capture_default_str()
      ->check(CLI::Range(5.0, 500.0));
  std::string on_leave = "hold";
  app.add_option("--on-leave", on_leave, "what PX4 is told when the swarm's LEAVE of the drone comes")
      ->capture_default_str()
      ->check(CLI::IsMember({"hold", "land"}));
  double check_s = 0;
  auto* check = app.add_option("--check", check_s,
                               "preflight: listen this many seconds to PX4, print what it says, command nothing")
                    ->expected(0, 1)
                    ->default_str("3");
  if (const auto code = dg::util::parse_command_line(app, argc, argv)) return *code;
  if (options.ids.empty()) {
    std::fprintf(stderr, "dg-px4: --id or --ids is required\n");
    return 2;
  }
  options.on_leave = on_leave == "land" ? dg::px4::Command::Land : dg::px4::Command::Hold;
  return dg::util::run_main("dg-px4", process, [&] {
    options.params = dg::params::load(dg::params::defaults(), params_file).px4_bridge;
    if (*check) return dg::px4_node::check(options, check_s > 0 ? check_s : 3.0);
    return dg::px4_node::run(options);
  });
}
