#pragma once
// dg-agent's DDS adapter (paper III-D, DESIGN §5.4): for each hosted drone, its own scans build a
// local map, and at 5 Hz planner::AgentPlanner replans from the state of the trajectory being
// flown toward the drone's slot on the DVS, clear of obstacles and of the other drones' broadcast
// trajectories. Drones on the formation's outline forward their FoV clouds to dg-mapper.
#include <vector>

#include "planner/agent.hpp"

namespace dg::agent_node {

struct Options {
  std::vector<int> ids;  // drones hosted by this process
  planner::AgentParams agent;
  double rate_hz = 5.0;
  double lead_s = 0.05;        // a plan starts this far ahead of now (compute time)
  double dvs_timeout_s = 1.0;  // a DVS older than this (no new one) counts as lost: fly the plan, then brake
  double stale_others_s = 1.0;  // a drone not heard from for this long is gone (it sends at 5 Hz)
};

int run(const Options& options);

}  // namespace dg::agent_node
