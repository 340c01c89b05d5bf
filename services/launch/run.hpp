#pragma once
// Flies a plan (launch/plan.hpp): the emulated link's namespaces, the plan's processes in its order
// on one mission clock, supervised until dg-record says the mission is done, dg-ctl reaches the
// time limit, a process fails or a signal arrives, with the plan's faults on their mission times;
// then every process stopped, their stale shared memory removed and the run folder completed:
// processes.json, and metrics.json with how the network delivered.
#include "launch/plan.hpp"

namespace dg::launch {

// plan.out and its logs/ exist. Returns the exit code: 0 success, 1 the mission or a process failed.
int fly(const Plan& plan);

}  // namespace dg::launch
