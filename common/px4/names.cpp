#include "px4/names.hpp"

#include <cctype>
#include <stdexcept>

#include "px4_msgs/msg/OffboardControlMode.h"
#include "px4_msgs/msg/TrajectorySetpoint.h"
#include "px4_msgs/msg/VehicleCommand.h"
#include "px4_msgs/msg/VehicleOdometry.h"
#include "px4_msgs/msg/VehicleStatus.h"

namespace dg::px4 {

namespace m = px4_msgs::msg;

const StreamInfo& info(Stream s) {
  // OffboardControlMode is not a versioned message in v1.16: version 0, no suffix.
  static const StreamInfo table[] = {
      {true, "vehicle_odometry", "px4_msgs/msg/VehicleOdometry", m::VehicleOdometry_Constants::MESSAGE_VERSION},
      {true, "vehicle_status", "px4_msgs/msg/VehicleStatus", m::VehicleStatus_Constants::MESSAGE_VERSION},
      {false, "trajectory_setpoint", "px4_msgs/msg/TrajectorySetpoint",
       m::TrajectorySetpoint_Constants::MESSAGE_VERSION},
      {false, "offboard_control_mode", "px4_msgs/msg/OffboardControlMode", 0},
      {false, "vehicle_command", "px4_msgs/msg/VehicleCommand", m::VehicleCommand_Constants::MESSAGE_VERSION},
  };
  return table[static_cast<int>(s)];
}

ros2::WireName wire_name(const std::string& ns, Stream s) {
  for (char c : ns)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_')
      throw std::invalid_argument("PX4 namespace '" + ns + "' has a character other than a letter, digit or _");
  if (!ns.empty() && std::isdigit(static_cast<unsigned char>(ns.front())))
    throw std::invalid_argument("PX4 namespace '" + ns + "' starts with a digit");
  const StreamInfo& i = info(s);
  std::string topic = (ns.empty() ? "" : "/" + ns) + "/fmu/" + (i.from_px4 ? "out/" : "in/") + i.name;
  if (i.version != 0) topic += "_v" + std::to_string(i.version);
  return ros2::wire_name(topic, i.ros_type);
}

std::string px4_namespace(const std::string& pattern, int id) {
  std::string ns = pattern;
  for (auto at = ns.find("{id}"); at != std::string::npos; at = ns.find("{id}")) ns.replace(at, 4, std::to_string(id));
  return ns;
}

}  // namespace dg::px4
