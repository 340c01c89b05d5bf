#pragma once
// PX4's frames and the project's (docs/px4.md). The project's world is ENU (x east, y north, z up)
// and a body is FLU (x forward, y left, z up), yaw about z from x; PX4's local frame is NED (x
// north, y east, z down), or FRD (x forward at start, y right, z down) without a heading reference,
// and its body frame FRD, yaw about z (down) from x. No DDS: dg-px4 and the emulated PX4 share it.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <string>

#include "px4_msgs/msg/VehicleOdometry.h"

namespace dg::px4 {

// NED <-> ENU swaps x and y and turns z over: the map is its own inverse.
Eigen::Vector3d ned_to_enu(const Eigen::Vector3d& v);
inline Eigen::Vector3d enu_to_ned(const Eigen::Vector3d& v) { return ned_to_enu(v); }
// FRD <-> FLU turns y and z over, also its own inverse; for a world-fixed FRD frame (no heading
// reference) the project's world is its FLU twin.
Eigen::Vector3d frd_to_flu(const Eigen::Vector3d& v);

// PX4's attitude q (body FRD in NED, Hamilton w x y z) as the project's (body FLU in ENU).
Eigen::Quaterniond ned_frd_to_enu_flu(const Eigen::Quaterniond& q);
// The heading of a body FLU in ENU: the yaw of its x axis about z, in (-pi, pi].
double yaw_of(const Eigen::Quaterniond& q_enu_flu);
// Headings: ENU's from east counter-clockwise, NED's from north clockwise; both in (-pi, pi].
double yaw_enu_to_ned(double yaw);
inline double yaw_ned_to_enu(double yaw) { return yaw_enu_to_ned(yaw); }
double wrap_angle(double a);  // into (-pi, pi]

// A VehicleOdometry in the project's world: where the vehicle is, how fast, its heading, and when
// PX4 sampled it (its boot clock).
struct WorldPose {
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero();
  double yaw = 0.0;
  std::uint64_t sample_us = 0;
};

// Why `m` cannot be taken as the vehicle's state, or "" when it can: a frame PX4 calls unknown, a
// velocity in a world frame other than the pose's, a position, velocity or attitude that is
// invalid (NaN) or past the limits.
std::string problem(const px4_msgs::msg::VehicleOdometry& m);
// `m` in the project's world; `m` must have no problem(). A body-frame velocity is turned into the
// world by the attitude.
WorldPose to_world(const px4_msgs::msg::VehicleOdometry& m);
// What the emulated PX4 reports (pose and velocity in NED, velocity_frame NED, the attitude of a
// level body at `yaw`), sampled at `sample_us`: the inverse of to_world.
px4_msgs::msg::VehicleOdometry from_world(const WorldPose& pose);

}  // namespace dg::px4
