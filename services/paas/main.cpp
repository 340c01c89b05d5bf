// dg-paas: partitioning and assignment on every join, leave or shape change (paper III-A).
#include <CLI/CLI.hpp>

#include "limits/limits.hpp"
#include "params/params.hpp"
#include "paas/paas_node.hpp"
#include "util/process.hpp"

int main(int argc, char** argv) {
  CLI::App app{"dg-paas: publishes a new FormationAssignment on every join, leave or shape change"};
  dg::util::ProcessOptions process;
  dg::util::add_process_options(app, process);
  dg::paas::Options options;
  std::string params_file;
  dg::util::add_params_option(app, params_file);
  double r_a = 0.2, h = 1.5, width = 0.0;  // the mission's
  app.add_option("--shape", options.shape, "built-in shape or YAML file (else wait for dg/formation/shape)");
  app.add_option("--r-agent", r_a, "agent radius r_a, m")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--h", h, "spacing factor h >= 1: l_s = 2 h r_a")->capture_default_str();
  app.add_option("--width", width, "desired y-extent of the --shape formation, m (0: smallest safe)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, dg::limits::kMaxWidth));
  app.add_option("--d-z", options.d_z, "layer spacing of sliced solids, m")->capture_default_str();
  if (const auto code = dg::util::parse_command_line(app, argc, argv)) return *code;
  return dg::util::run_main("dg-paas", process, [&] {
    const dg::params::Params p = dg::params::load(dg::params::defaults(), params_file);
    options.params = p.paas;
    options.params.r_agent = r_a;
    options.params.h = h;
    options.params.width = width;
    options.liveness = p.paas_liveness;
    return dg::paas::run(options);
  });
}
