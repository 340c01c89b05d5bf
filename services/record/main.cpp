// dg-record: the run folder of a multi-process mission, the same as `dg-run --out` (design.md §2, §7).
#include <CLI/CLI.hpp>

#include "record/record_node.hpp"
#include "util/process.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "dg-record: writes the drones' states, the DVS, assignments, events, the swarm map and the mission "
      "metrics to a folder"};
  dg::util::ProcessOptions process;
  dg::util::add_process_options(app, process);
  dg::record::Options options;
  app.add_option("--out", options.out, "run folder (created)")->required();
  app.add_option("--scenario", options.scenario, "scenario YAML: world, radius, goal and time limit for metrics.json");
  app.add_option("--repair-after", options.repair_after_s,
                 "mission s a joined drone may go unheard before one more participant listens for it")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  if (const auto code = dg::util::parse_command_line(app, argc, argv)) return *code;
  return dg::util::run_main("dg-record", process, [&] { return dg::record::run(options); });
}
