#pragma once
// dg-sim's DDS adapter: the emulated world, one vehicle and one LiDAR per drone (design.md §2).
// Drones enter with a JOIN event (hovering at its position) and leave with a LEAVE. A drone flies
// its latest dg/agent/trajectory through a sim::Vehicle: ideal tracking (its state is the
// trajectory's at mission time now) or the second-order model with lag and acceleration noise.
#include <string>
#include <vector>

#include "sim/lidar.hpp"
#include "sim/vehicle.hpp"

namespace dg::sim_node {

struct Options {
  std::string scenario;  // YAML file whose `world:` section is simulated
  sim::LidarParams lidar;
  sim::VehicleParams vehicle;  // its seed is set per drone
  double odom_hz = 50.0;
  // The drones simulated here (empty: all). dg-launch runs one dg-sim per agent host, beside it:
  // on a real drone the autopilot and the LiDAR are on board, so a plan and the odometry never cross
  // the link between the drone's planner and its vehicle.
  std::vector<int> ids;
};

int run(const Options& options);

}  // namespace dg::sim_node
