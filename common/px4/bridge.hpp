#pragma once
// The rules of dg-px4 (docs/px4.md), one drone's bridge between the swarm and its PX4, with no DDS:
// the service feeds it what it hears and writes what tick() returns.
//
//   Waiting    until PX4's odometry and status are heard (and its clock is mapped)
//   Warming    the offboard heartbeat and a hold setpoint where the drone is stream for warmup_s
//              before anything is asked: PX4 refuses offboard without a stream above 2 Hz over the
//              last second
//   Engaging   offboard mode and arming are asked for every command_retry_s until the status says
//              both (PX4 answers by its status, which the bridge reads, rather than by an ack)
//   Engaged    the current plan sampled at each tick; a plan missing, ended, or not renewed for
//              plan_timeout_s (its agent stopped) holds where the drone is until a fresh one comes
//   Left       PX4 left offboard, failed safe, disarmed or went silent: the drone leaves the swarm
//              with that reason, and the bridge stops commanding, leaving PX4 to the pilot and its
//              own failsafes; or the swarm's LEAVE of the drone came: PX4 is told to hold (or land)
//              once and the bridge stops
// The heartbeat and a setpoint go out at every tick from Warming until Left, holding or not, so the
// heartbeat never stops while PX4 is in offboard on the bridge's word.
#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "px4_msgs/msg/OffboardControlMode.h"
#include "px4_msgs/msg/TrajectorySetpoint.h"
#include "px4_msgs/msg/VehicleCommand.h"
#include "px4_msgs/msg/VehicleStatus.h"
#include "px4/clock.hpp"
#include "px4/frames.hpp"
#include "px4/params.hpp"
#include "px4/setpoint.hpp"
#include "traj/trajectory.hpp"

namespace dg::px4 {

// The drone as dg/agent/odom carries it, in the project's frame and mission time. Its acceleration
// is the feed-forward of the setpoint being flown (zero while holding): VehicleOdometry has none,
// and the planners start from the acceleration the vehicle is flying.
struct DroneState {
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero(), a = Eigen::Vector3d::Zero();
  double yaw = 0.0;
  std::int64_t stamp_ns = 0;
};

struct BridgeOutput {
  std::optional<px4_msgs::msg::OffboardControlMode> heartbeat;
  std::optional<px4_msgs::msg::TrajectorySetpoint> setpoint;
  std::vector<px4_msgs::msg::VehicleCommand> commands;
  std::vector<Command> command_kinds;  // the same, by kind, for the log
  std::optional<std::string> leave;    // the drone leaves the swarm for this reason
};

struct BridgeStats {
  std::uint64_t setpoints = 0, followed = 0, held = 0;
  std::uint64_t holds = 0;  // times an engaged drone went from following to holding
  // ms from when each plan could first be flown (heard, its start reached, PX4 in offboard) to its
  // first setpoint.
  std::vector<double> plan_wait_ms;
};

class Bridge {
 public:
  enum class Phase { Waiting, Warming, Engaging, Engaged, Left };
  // `system_id`: PX4's MAV_SYS_ID, the commands' target_system. `on_leave`: Hold or Land, what PX4
  // is told when the swarm's LEAVE of the drone comes. Throws std::invalid_argument on bad params.
  Bridge(const BridgeParams& params, int system_id, Command on_leave);

  // PX4's odometry (to_world of a valid sample, published at `published_us` on PX4's clock) heard
  // at heard_ns: the drone's state to publish.
  DroneState on_odometry(const WorldPose& pose, std::uint64_t published_us, std::int64_t heard_ns);
  void on_status(const px4_msgs::msg::VehicleStatus& m, std::int64_t heard_ns);
  // The drone's plan from its agent (its own t0), heard at heard_ns.
  void on_plan(traj::Trajectory plan, std::int64_t heard_ns);
  // Someone else's LEAVE of the drone (the scenario, an operator): the next tick tells PX4 and stops.
  void on_swarm_leave() { swarm_left_ = true; }

  BridgeOutput tick(std::int64_t now_ns);

  Phase phase() const { return phase_; }
  const std::string& left_reason() const { return left_reason_; }
  bool holding() const { return holding_; }
  const BridgeStats& stats() const { return stats_; }

 private:
  struct Plan {
    traj::Trajectory plan;
    std::int64_t heard_ns;
    bool flown = false;
  };
  BridgeOutput leave(std::string reason);
  const Plan* current(std::int64_t now_ns);

  BridgeParams params_;
  int system_id_;
  Command on_leave_;
  BootClock clock_;
  Phase phase_ = Phase::Waiting;
  std::string left_reason_;
  bool swarm_left_ = false;

  std::optional<WorldPose> pose_;  // the latest odometry
  std::optional<px4_msgs::msg::VehicleStatus> status_;
  std::int64_t status_ns_ = 0;
  std::int64_t warm_ns_ = 0, next_command_ns_ = 0, engaged_ns_ = 0;

  std::vector<Plan> plans_;  // by increasing t0: the current one first, then any not yet started
  std::int64_t newest_plan_ns_ = 0;

  bool holding_ = true;
  Eigen::Vector3d hold_at_ = Eigen::Vector3d::Zero();
  double yaw_ = 0.0;                                        // held from when the bridge took over
  Eigen::Vector3d feed_forward_ = Eigen::Vector3d::Zero();  // ENU, the setpoint's acceleration
  BridgeStats stats_;
};

const char* to_string(Bridge::Phase p);
// PX4's name of a navigation state ("offboard", "hold", "land", ...), for the reasons.
std::string nav_state_name(int nav_state);

}  // namespace dg::px4
