// dg-viz: the swarm live in Foxglove or a browser, over the Foxglove WebSocket protocol (docs/viz.md).
#include <CLI/CLI.hpp>

#include "util/process.hpp"
#include "viz/viz_node.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "dg-viz: serves the swarm live (drones, paths, world, swarm map, DVS, safety, events) over the Foxglove "
      "WebSocket protocol, and the live page at http://BIND:PORT/"};
  dg::util::ProcessOptions process;
  dg::util::add_process_options(app, process);
  dg::viz::NodeOptions options;
  app.add_option("--scenario", options.scenario, "scenario YAML: world, radius and goal")->required();
  app.add_option("--bind", options.bind, "address to listen at")->capture_default_str();
  app.add_option("--port", options.port, "port (0: any free one, printed)")
      ->capture_default_str()
      ->check(CLI::Range(0, 65535));
  app.add_option("--client-buffer", options.client_buffer_mib,
                 "MiB queued per client at most; a slower client loses messages")
      ->capture_default_str()
      ->check(CLI::Range(1, 1024));
  app.add_option("--max-clients", options.max_clients, "clients at once")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  app.add_option("--stats", options.stats, "write the server's statistics as JSON here at exit");
  if (const auto code = dg::util::parse_command_line(app, argc, argv)) return *code;
  return dg::util::run_main("dg-viz", process, [&] { return dg::viz::run(options); });
}
