#pragma once
// dg-sim's DDS adapter: the emulated world, one vehicle and one LiDAR per drone (design.md §2).
// Drones enter with a JOIN event (hovering at its position) and leave with a LEAVE. A drone flies
// its latest dg/agent/trajectory through a sim::Vehicle at a disturbance level (sim/disturbance.hpp),
// as the runner's do: its estimate goes out on dg/agent/odom and registers its scans, for the
// planners; its truth on dg/sim/truth, which only dg-record hears, for the metrics. Between each
// plan and its vehicle flies the runner's last-line filter (safety::Guard), on what the drone has on
// board: its own estimate and scans, and every drone's odometry on dg/agent/odom.
//
// With `px4` (dg-sim --px4, docs/px4.md) each vehicle is flown by an emulated PX4 (px4::Autopilot)
// instead: it hears no plan but PX4's offboard topics in its namespace (rt/px4_<id>/fmu/in/...,
// written by dg-px4), and its estimate goes out as PX4's VehicleOdometry and VehicleStatus
// (rt/px4_<id>/fmu/out/...), which dg-px4 turns into dg/agent/odom. The truth and the scans are
// the same either way, so the metrics measure both alike.
#include <optional>
#include <string>
#include <vector>

#include "px4/params.hpp"
#include "sim/disturbance.hpp"
#include "sim/lidar.hpp"

namespace dg::sim_node {

struct Options {
  std::string scenario;  // YAML file whose `world:` section is simulated
  sim::LidarParams lidar;
  sim::Flight flight;                          // seeded per drone from lidar.seed
  std::optional<safety::FilterParams> filter;  // none: the vehicles fly the plans unfiltered
  double odom_hz = 50.0;
  // The drones simulated here (empty: all). dg-launch runs one dg-sim per agent host, beside it:
  // on a real drone the autopilot and the LiDAR are on board, so a plan and the odometry never cross
  // the link between the drone's planner and its vehicle.
  std::vector<int> ids;
  // The emulated PX4 of each drone: its namespace (px4_<id>), MAV_SYS_ID id + 1, its rules.
  bool px4 = false;
  px4::AutopilotParams autopilot;
  // sim::CutOff's window: then dg-sim exits (util::kExitUnheard) to be started again. Longer than
  // dg-agent's own, so that a host cut off restarts first. Not with --px4.
  double unheard_restart_s = 10.0;
};

int run(const Options& options);

}  // namespace dg::sim_node
