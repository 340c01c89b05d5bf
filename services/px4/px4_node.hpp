#pragma once
// dg-px4's DDS adapter (docs/px4.md): a bridge (px4::Bridge) per drone between the swarm and the
// drone's PX4 over uXRCE-DDS. From PX4: VehicleOdometry -> dg/agent/odom, VehicleStatus -> the
// bridge's rules; from the swarm: the drone's dg/agent/trajectory and the LEAVE events; to PX4: the
// heartbeat, the setpoints and the commands of each tick at `rate_hz` (mission time), and to the
// swarm the LEAVE of a drone whose PX4 took it out of offboard.
#include <string>
#include <vector>

#include "px4/params.hpp"
#include "px4/setpoint.hpp"

namespace dg::px4_node {

struct Options {
  std::vector<int> ids;                 // one bridge each (on a drone: its own id alone)
  std::string ns_pattern = "px4_{id}";  // PX4's UXRCE_DDS_NS; {id} is the drone's id
  int system_id = 0;                    // MAV_SYS_ID; 0: each drone's id + 1
  double rate_hz = 50.0;
  px4::Command on_leave = px4::Command::Hold;
  px4::BridgeParams params;
};

int run(const Options& options);
// --check: listens for `seconds` to each drone's PX4, prints what it heard, commands nothing. 0 when
// every PX4 was heard with the expected system id, 1 otherwise.
int check(const Options& options, double seconds);

}  // namespace dg::px4_node
