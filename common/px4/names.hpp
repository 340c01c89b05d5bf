#pragma once
// The DDS names of the PX4 topics the bridge speaks, as PX4's uXRCE-DDS client makes them (docs/px4.md):
// topic rt/[<namespace>/]fmu/<in|out>/<name>[_v<N>], where <namespace> is the client's
// (UXRCE_DDS_NS, e.g. px4_3 for a vehicle of several) and _v<N> is appended for a message whose
// MESSAGE_VERSION N is not 0 (PX4 v1.16: VehicleStatus is version 1); type px4_msgs::msg::dds_::<Type>_.
// No DDS: dg-px4, the emulated PX4 and the tests share it.
#include <cstdint>
#include <string>

#include "ros2/names.hpp"

namespace dg::px4 {

enum class Stream {
  Odometry,   // fmu/out/vehicle_odometry         VehicleOdometry       PX4 -> bridge
  Status,     // fmu/out/vehicle_status_v1        VehicleStatus
  Setpoint,   // fmu/in/trajectory_setpoint       TrajectorySetpoint    bridge -> PX4
  Heartbeat,  // fmu/in/offboard_control_mode     OffboardControlMode
  Command,    // fmu/in/vehicle_command           VehicleCommand
};

struct StreamInfo {
  bool from_px4;          // PX4 writes it (fmu/out), else it reads it (fmu/in)
  const char* name;       // vehicle_status
  const char* ros_type;   // px4_msgs/msg/VehicleStatus
  std::uint32_t version;  // the message's MESSAGE_VERSION
};
const StreamInfo& info(Stream s);

// Throws std::invalid_argument unless `ns` is empty or, as PX4 takes UXRCE_DDS_NS, letters, digits
// and underscores not starting with a digit.
ros2::WireName wire_name(const std::string& ns, Stream s);

// Drone `id`'s namespace under `pattern`, whose {id} is the id: px4_namespace("px4_{id}", 3) is
// "px4_3", as dg-px4 --px4-namespace and dg-sim --px4 name a vehicle of several.
std::string px4_namespace(const std::string& pattern, int id);

}  // namespace dg::px4
