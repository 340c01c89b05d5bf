#include "px4/validate.hpp"

#include <cmath>

#include "limits/limits.hpp"

namespace dg::px4 {

namespace {

// "" when each component of `a` is NaN or within `bound`; `norm`: the bound is on the vector's norm.
std::string check3(const char* what, const std::array<float, 3>& a, double bound, bool norm) {
  double sq = 0;
  for (float x : a) {
    if (std::isnan(x)) continue;
    if (!std::isfinite(x)) return std::string(what) + " is infinite";
    if (!norm && std::abs(x) > bound) return std::string(what) + " is past its limit";
    sq += double(x) * x;
  }
  if (norm && std::sqrt(sq) > bound) return std::string(what) + " is past its limit";
  return "";
}

}  // namespace

std::string problem(const px4_msgs::msg::VehicleStatus& m) {
  namespace C = px4_msgs::msg::VehicleStatus_Constants;
  if (m.arming_state() != C::ARMING_STATE_DISARMED && m.arming_state() != C::ARMING_STATE_ARMED)
    return "arming_state " + std::to_string(m.arming_state()) + " is neither disarmed nor armed";
  if (m.nav_state() >= C::NAVIGATION_STATE_MAX)
    return "nav_state " + std::to_string(m.nav_state()) + " is past the last";
  return "";
}

std::string problem(const px4_msgs::msg::TrajectorySetpoint& m) {
  for (const std::string& p : {check3("position", m.position(), limits::kMaxCoordinate, false),
                               check3("velocity", m.velocity(), limits::kMaxSpeed, true),
                               check3("acceleration", m.acceleration(), limits::kMaxAcceleration, true)})
    if (!p.empty()) return p;
  if (!std::isnan(m.yaw()) && !(std::abs(m.yaw()) <= M_PI + 1e-6)) return "yaw is not in [-pi, pi]";
  return "";
}

std::string problem(const px4_msgs::msg::OffboardControlMode& m) {
  if (m.attitude() || m.body_rate() || m.thrust_and_torque() || m.direct_actuator())
    return "controls attitude, body rate, thrust or actuators, which the emulated PX4 does not fly";
  if (!m.position() && !m.velocity() && !m.acceleration()) return "controls nothing";
  return "";
}

std::string problem(const px4_msgs::msg::VehicleCommand& m) {
  namespace C = px4_msgs::msg::VehicleCommand_Constants;
  if (m.command() != C::VEHICLE_CMD_COMPONENT_ARM_DISARM && m.command() != C::VEHICLE_CMD_DO_SET_MODE &&
      m.command() != C::VEHICLE_CMD_NAV_LAND)
    return "command " + std::to_string(m.command()) + " is not one the emulated PX4 knows";
  for (double p : {double(m.param1()), double(m.param2()), double(m.param3())})
    if (!std::isfinite(p)) return "a parameter is not finite";
  return "";
}

}  // namespace dg::px4
