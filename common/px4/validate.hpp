#pragma once
// Receive-side checks of PX4's messages (as msgs/validate.hpp's of the project's): each returns why
// a sample is refused, or "" when it is taken. The bridge checks what PX4 writes (the odometry's
// checks are px4::problem in frames.hpp), the emulated PX4 what the bridge writes.
#include <string>

#include "px4_msgs/msg/OffboardControlMode.h"
#include "px4_msgs/msg/TrajectorySetpoint.h"
#include "px4_msgs/msg/VehicleCommand.h"
#include "px4_msgs/msg/VehicleStatus.h"

namespace dg::px4 {

// Arming state disarmed or armed, a navigation state PX4 has.
std::string problem(const px4_msgs::msg::VehicleStatus& m);
// Each component a number within the limits (coordinates, speed, acceleration) or NaN (not
// controlled); a yaw in [-pi, pi] or NaN.
std::string problem(const px4_msgs::msg::TrajectorySetpoint& m);
// Position, velocity or acceleration control: the emulated PX4 flies no attitude, rate, thrust or
// actuator setpoints.
std::string problem(const px4_msgs::msg::OffboardControlMode& m);
// A command the emulated PX4 knows (arm/disarm, set mode, land) with finite parameters.
std::string problem(const px4_msgs::msg::VehicleCommand& m);

}  // namespace dg::px4
