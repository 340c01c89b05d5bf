#include "px4/setpoint.hpp"

#include <algorithm>
#include <cmath>

#include "px4/frames.hpp"

namespace dg::px4 {

namespace {

std::array<float, 3> ned(const Eigen::Vector3d& enu) {
  const Eigen::Vector3d v = enu_to_ned(enu);
  return {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
}
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr std::array<float, 3> kNaN3 = {kNaN, kNaN, kNaN};

px4_msgs::msg::TrajectorySetpoint base(double yaw_enu, std::uint64_t stamp_us) {
  px4_msgs::msg::TrajectorySetpoint s;
  s.timestamp(stamp_us);
  s.jerk(kNaN3);
  s.yaw(static_cast<float>(yaw_enu_to_ned(yaw_enu)));
  s.yawspeed(kNaN);
  return s;
}

}  // namespace

px4_msgs::msg::TrajectorySetpoint follow(const traj::Trajectory& plan, std::int64_t t_ns, double yaw_enu,
                                         std::uint64_t stamp_us) {
  const double t = std::clamp(plan.local_time(t_ns), 0.0, plan.duration());
  auto s = base(yaw_enu, stamp_us);
  s.position(ned(plan.position(t)));
  s.velocity(ned(plan.velocity(t)));
  s.acceleration(ned(plan.acceleration(t)));
  return s;
}

px4_msgs::msg::TrajectorySetpoint hold(const Eigen::Vector3d& at_enu, double yaw_enu, std::uint64_t stamp_us) {
  auto s = base(yaw_enu, stamp_us);
  s.position(ned(at_enu));
  s.velocity({0.0f, 0.0f, 0.0f});
  s.acceleration(kNaN3);
  return s;
}

px4_msgs::msg::OffboardControlMode heartbeat(std::uint64_t stamp_us) {
  px4_msgs::msg::OffboardControlMode m;
  m.timestamp(stamp_us);
  m.position(true);
  m.velocity(true);
  m.acceleration(true);
  return m;
}

const char* to_string(Command c) {
  switch (c) {
    case Command::Arm:
      return "arm";
    case Command::Offboard:
      return "offboard";
    case Command::Hold:
      return "hold";
    case Command::Land:
      return "land";
  }
  return "?";
}

px4_msgs::msg::VehicleCommand command(Command c, int target_system, std::uint64_t stamp_us) {
  namespace C = px4_msgs::msg::VehicleCommand_Constants;
  px4_msgs::msg::VehicleCommand m;
  m.timestamp(stamp_us);
  m.target_system(static_cast<std::uint8_t>(target_system));
  m.target_component(1);  // the autopilot
  m.source_system(static_cast<std::uint8_t>(target_system));
  m.source_component(1);
  m.from_external(true);
  switch (c) {
    case Command::Arm:
      m.command(C::VEHICLE_CMD_COMPONENT_ARM_DISARM);
      m.param1(1.0f);
      break;
    case Command::Offboard:
      m.command(C::VEHICLE_CMD_DO_SET_MODE);
      m.param1(kCustomModeEnabled);
      m.param2(kMainModeOffboard);
      break;
    case Command::Hold:
      m.command(C::VEHICLE_CMD_DO_SET_MODE);
      m.param1(kCustomModeEnabled);
      m.param2(kMainModeAuto);
      m.param3(kSubModeLoiter);
      break;
    case Command::Land:
      m.command(C::VEHICLE_CMD_NAV_LAND);
      break;
  }
  return m;
}

}  // namespace dg::px4
