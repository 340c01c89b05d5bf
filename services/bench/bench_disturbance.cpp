// dg-bench disturbance: what each disturbance level of the parameter file does to a hovering drone
// (sim::hover_error): the true position error, the error between neighbours, and the localisation
// error the planners get. The numbers design.md §4.8 quotes.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <string>

#include "output.hpp"
#include "params/params.hpp"
#include "sim/disturbance.hpp"
#include "util/process.hpp"

using namespace dg;

int bench_disturbance(int argc, char** argv) {
  CLI::App app{"dg-bench disturbance: hover and localisation error of each disturbance level"};
  std::string json_path, params_file;
  int drones = 10;
  double seconds = 300.0;
  std::uint64_t seed = 1;
  app.add_option("--drones", drones, "drones per level")->check(CLI::Range(2, 100))->capture_default_str();
  app.add_option("--seconds", seconds, "hover time per level, s")
      ->check(CLI::Range(1.0, 3600.0))
      ->capture_default_str();
  app.add_option("--seed", seed, "of the disturbance")->capture_default_str();
  app.add_option("--json", json_path, "write the results as JSON to this file");
  util::add_params_option(app, params_file);
  if (const auto code = dg::util::parse_command_line(app, argc, argv)) return *code;
  const params::Params p = params::load(params::defaults(), params_file);

  std::printf("%d drones hovering %.0f s per level (true position against the hover point; m)\n", drones, seconds);
  std::printf("%-8s %9s %9s %9s %11s %13s\n", "level", "axis rms", "3-D rms", "3-D max", "pair rms", "localis. rms");
  nlohmann::json out = nlohmann::json::array();
  for (const sim::Level l : sim::kLevels) {
    const sim::HoverError e = sim::hover_error(sim::flight(p.vehicle, p.level(l)), seed, drones, seconds);
    std::printf("%-8s %9.4f %9.4f %9.4f %11.4f %13.4f\n", sim::to_string(l), e.per_axis_rms, e.rms, e.max,
                e.relative_rms, e.localisation_rms);
    out.push_back({{"level", sim::to_string(l)},
                   {"per_axis_rms", e.per_axis_rms},
                   {"rms", e.rms},
                   {"max", e.max},
                   {"relative_rms", e.relative_rms},
                   {"localisation_rms", e.localisation_rms}});
  }
  std::printf(
      "\npair rms: the difference of two neighbours' errors, what eats into their separation (the shared gust\n"
      "moves both alike). localis. rms: the odometry's position against the truth, as the planners get it\n"
      "(drift, white noise and the delay's lag; at rest the lag is small).\n");
  return write_json(json_path, out, "disturbance");
}
