// dg-guidance: the DVS primitive search and trajectory optimization at 5 Hz (paper III-B, III-C).
#include <CLI/CLI.hpp>

#include "params/params.hpp"
#include "guidance/guidance_node.hpp"
#include "util/process.hpp"

int main(int argc, char** argv) {
  CLI::App app{"dg-guidance: publishes the DVS trajectory on dg/guidance/dvs"};
  dg::util::ProcessOptions process;
  dg::util::add_process_options(app, process);
  dg::guidance_node::Options options;
  std::string params_file;
  dg::util::add_params_option(app, params_file);
  double r_a = 0.2;  // the mission's
  app.add_option("--r-agent", r_a, "agent radius r_a, m")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option(
      "--delivery", options.delivery_out,
      "at exit, write how the agents' trajectories arrived here (received, lost, latency, stalls; JSON) to this file");
  if (const auto code = dg::util::parse_command_line(app, argc, argv)) return *code;
  return dg::util::run_main("dg-guidance", process, [&] {
    const dg::params::Params p = dg::params::load(dg::params::defaults(), params_file);
    options.params = p.guidance;
    options.params.r_agent = r_a;
    options.rate_hz = p.guidance_rate_hz;
    options.lead_s = p.guidance_lead_s;
    options.unheard_restart_s = p.guidance_unheard_restart_s;
    return dg::guidance_node::run(options);
  });
}
