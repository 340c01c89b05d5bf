#pragma once
// The emulated PX4 of dg-sim --px4 (docs/px4.md): PX4's offboard rules around the disturbance
// model's sim::Vehicle, with no DDS. It stands in for PX4 SITL, which cannot be installed here; it
// speaks PX4's messages and keeps these of PX4's rules, and no others:
//   - it starts disarmed in hold at its join point (as on a pad there: the scenarios start in the
//     air, and no take-off is flown);
//   - offboard mode is refused unless OffboardControlMode came above heartbeat_min_hz over the
//     last heartbeat_window_s; arming is refused in a failsafe and in offboard without that stream;
//     disarming is refused in flight unless forced (MAVLink's 21196), and a forced disarm in the
//     air is not flown as a fall: the vehicle holds;
//   - in offboard, armed, each TrajectorySetpoint is flown from when it came: its position,
//     velocity and acceleration (NaN: the estimate's position, or 0) as p + v t + a t^2 / 2 for
//     setpoint_span_s, then held at rest;
//   - a heartbeat silent for offboard_loss_s in offboard fails safe to hold (COM_OF_LOSS_T, with
//     hold as the loss action), where the failsafe stays until another mode is asked for;
//   - hold flies to rest where the vehicle believes it is; land descends at land_speed to the
//     ground and disarms there;
//   - a command for another MAVLink system is not for it.
// Its clock is mission time since it was made (at a time scale < 1 it runs at mission rate, as a
// lockstep SITL would).
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "px4_msgs/msg/OffboardControlMode.h"
#include "px4_msgs/msg/TrajectorySetpoint.h"
#include "px4_msgs/msg/VehicleCommand.h"
#include "px4_msgs/msg/VehicleOdometry.h"
#include "px4_msgs/msg/VehicleStatus.h"
#include "px4/params.hpp"
#include "sim/vehicle.hpp"

namespace dg::px4 {

struct AutopilotStats {
  std::uint64_t heartbeats = 0, setpoints = 0, failsafes = 0, refused = 0;
  double max_heartbeat_gap_s = 0.0;          // between two heartbeats while in offboard
  std::vector<double> setpoint_interval_ms;  // between two setpoints while in offboard
};

class Autopilot {
 public:
  enum class Answer { Accepted, Denied, NotForUs };
  // Flies `vehicle`, which outlives it; booted at the vehicle's time. Throws std::invalid_argument
  // on bad params or a system id outside [1, 255].
  Autopilot(sim::Vehicle& vehicle, int system_id, double ground_z, const AutopilotParams& params);

  void on_heartbeat(std::int64_t now_ns);
  void on_setpoint(const px4_msgs::msg::TrajectorySetpoint& m, std::int64_t now_ns);
  // `why` gets the reason of a denial.
  Answer on_command(const px4_msgs::msg::VehicleCommand& m, std::int64_t now_ns, std::string* why = nullptr);
  // Flies the vehicle to now_ns, failing safe first if the heartbeat stopped.
  void advance(std::int64_t now_ns);

  px4_msgs::msg::VehicleOdometry odometry() const;  // the estimate at the vehicle's time
  px4_msgs::msg::VehicleStatus status() const;

  bool heartbeat_ok(std::int64_t now_ns) const;
  bool armed() const { return armed_; }
  std::uint8_t nav_state() const { return nav_state_; }
  bool failsafe() const { return failsafe_; }
  const AutopilotStats& stats() const { return stats_; }

 private:
  std::uint64_t boot_us(std::int64_t t_ns) const { return static_cast<std::uint64_t>((t_ns - boot_ns_) / 1000); }
  void hold(std::int64_t now_ns);
  void set_mode(std::uint8_t nav_state, std::int64_t now_ns);

  sim::Vehicle& vehicle_;
  int system_id_;
  double ground_z_;
  AutopilotParams params_;
  std::int64_t boot_ns_;
  bool armed_ = false, failsafe_ = false;
  std::uint8_t nav_state_, intention_;
  std::int64_t nav_ns_;
  std::uint64_t armed_us_ = 0;
  std::deque<std::int64_t> heartbeats_;  // over the last window
  std::int64_t last_heartbeat_ns_ = -1, last_setpoint_ns_ = -1;
  double yaw_ = 0.0;  // ENU: the last setpoint's heading, flown at once
  AutopilotStats stats_;
};

}  // namespace dg::px4
