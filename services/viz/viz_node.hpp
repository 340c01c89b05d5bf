#pragma once
// dg-viz's DDS adapter (docs/viz.md): hears the swarm as dg-record does (runner/intake.hpp, the same
// MissionMeter) and serves it live over the Foxglove WebSocket protocol (viz/server.hpp), with the
// live page of the report viewer at http://BIND:PORT/.
#include <cstddef>
#include <string>

namespace dg::viz {

struct NodeOptions {
  std::string scenario;  // world, r_a and goal: the page's map and the meter's limits
  std::string bind = "127.0.0.1";
  int port = 8765;
  std::size_t client_buffer_mib = 4;
  std::size_t max_clients = 16;
  std::string stats;  // JSON of the server's statistics, written at exit; empty: none
};

int run(const NodeOptions& options);

}  // namespace dg::viz
