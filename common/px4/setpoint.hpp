#pragma once
// What the bridge writes to PX4 (docs/px4.md), in PX4's NED frame and boot-clock microseconds. No DDS.
//   follow    the plan at time t: position, velocity and acceleration; jerk NaN (PX4 only logs it)
//   hold      at a point: position, velocity 0 (stop there); acceleration NaN, for PX4's own
//             controller to choose
// Both set the yaw the bridge holds (the vehicle's heading when it took over) and leave yawspeed
// NaN: the swarm plans no heading, and a held yaw keeps a LiDAR's view steady.
#include <Eigen/Core>

#include <cstdint>

#include "px4_msgs/msg/OffboardControlMode.h"
#include "px4_msgs/msg/TrajectorySetpoint.h"
#include "px4_msgs/msg/VehicleCommand.h"
#include "traj/trajectory.hpp"

namespace dg::px4 {

// `plan` at mission time t_ns, clamped into its span; yaw_enu in the project's frame.
px4_msgs::msg::TrajectorySetpoint follow(const traj::Trajectory& plan, std::int64_t t_ns, double yaw_enu,
                                         std::uint64_t stamp_us);
px4_msgs::msg::TrajectorySetpoint hold(const Eigen::Vector3d& at_enu, double yaw_enu, std::uint64_t stamp_us);

// The heartbeat of offboard mode: the setpoints control position, velocity and acceleration.
px4_msgs::msg::OffboardControlMode heartbeat(std::uint64_t stamp_us);

enum class Command { Arm, Offboard, Hold, Land };
const char* to_string(Command c);
// PX4's custom modes as MAVLink's DO_SET_MODE carries them (param1 1: custom, param2 main mode,
// param3 sub mode): offboard is main mode 6; hold is AUTO (4) / LOITER (3).
inline constexpr float kCustomModeEnabled = 1, kMainModeAuto = 4, kMainModeOffboard = 6, kSubModeLoiter = 3;
// `c` for the vehicle of MAVLink system `target_system`, from an external component (PX4 tells
// offboard computers by from_external).
px4_msgs::msg::VehicleCommand command(Command c, int target_system, std::uint64_t stamp_us);

}  // namespace dg::px4
