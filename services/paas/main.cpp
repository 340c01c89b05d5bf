// dg-paas: partitioning and assignment on every join, leave or shape change (paper III-A).
#include <CLI/CLI.hpp>

#include "paas/paas_node.hpp"
#include "util/process.hpp"

int main(int argc, char** argv) {
  CLI::App app{"dg-paas: publishes a new FormationAssignment on every join, leave or shape change"};
  dg::util::ProcessOptions process;
  dg::util::add_process_options(app, process);
  dg::paas::Options options;
  app.add_option("--shape", options.shape, "built-in shape or YAML file (else wait for dg/formation/shape)");
  app.add_option("--r-agent", options.params.r_agent, "agent radius r_a, m")->capture_default_str();
  app.add_option("--h", options.params.h, "spacing factor h >= 1: l_s = 2 h r_a")->capture_default_str();
  app.add_option("--width", options.params.width, "desired y-extent of the --shape formation, m (0: smallest safe)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--d-z", options.d_z, "layer spacing of sliced solids, m")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  return dg::util::run_main("dg-paas", process, [&] { return dg::paas::run(options); });
}
