// dg-guidance: the DVS primitive search and trajectory optimization at 5 Hz (paper III-B, III-C).
#include <CLI/CLI.hpp>

#include "guidance/guidance_node.hpp"
#include "util/process.hpp"

int main(int argc, char** argv) {
  CLI::App app{"dg-guidance: publishes the DVS trajectory on dg/guidance/dvs"};
  dg::util::ProcessOptions process;
  dg::util::add_process_options(app, process);
  dg::guidance_node::Options options;
  app.add_option("--r-agent", options.params.r_agent, "agent radius r_a, m")->capture_default_str();
  app.add_option("--margin", options.params.margin, "slot clearance beyond r_a, m")->capture_default_str();
  app.add_option("--delivery", options.delivery_out,
                 "at exit, write how the agents' trajectories arrived here (received, lost, latency, stalls; JSON) to this file");
  app.add_option("--rate", options.rate_hz, "plans per second")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--lead", options.lead_s, "a plan starts this many seconds ahead (compute + link delay)")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  return dg::util::run_main("dg-guidance", process, [&] { return dg::guidance_node::run(options); });
}
