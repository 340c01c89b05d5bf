#pragma once
// dg-agent's DDS adapter over planner::AgentHost (paper III-D): for each hosted drone, its own scans
// build a local map, and at the host's rate it replans from the state of the trajectory being flown
// toward the drone's slot on the DVS, clear of obstacles and of the other drones' broadcast
// trajectories. Drones on the formation's outline forward their FoV clouds to dg-mapper.
#include <vector>

#include "planner/agent_host.hpp"

namespace dg::agent_node {

struct Options {
  std::vector<int> ids;  // drones hosted by this process
  planner::AgentParams agent;
  planner::HostParams host;
};

int run(const Options& options);

}  // namespace dg::agent_node
