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
  // [decision] The plans aim at swarm_margin 0.3 m, wider than in process (PlannerParams: 0.15 m),
  // where a drone hears a neighbour's new plan in the same step. Between processes it hears it a
  // lead, a delivery and a solve later, on a loaded machine more: a drone cruising 0.55 m behind one
  // that braked hard closed in to 0.24 m in heart20 runs on local (docs/benchmarks.md, stop 18).
  planner::AgentParams agent = [] {
    planner::AgentParams a;
    a.planner.swarm_margin = 0.3;
    return a;
  }();
  double rate_hz = 5.0;
  double lead_s = 0.05;        // a plan starts this far ahead of now (compute time)
  double dvs_timeout_s = 1.0;  // a DVS older than this (no new one) counts as lost: fly the plan, then brake
  double stale_others_s = 1.0;  // a drone not heard from for this long is gone (it sends at 5 Hz)
};

int run(const Options& options);

}  // namespace dg::agent_node
