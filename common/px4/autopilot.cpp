#include "px4/autopilot.hpp"

#include <cmath>
#include <stdexcept>

#include "px4/frames.hpp"
#include "px4/setpoint.hpp"
#include "util/clock.hpp"

namespace dg::px4 {

namespace S = px4_msgs::msg::VehicleStatus_Constants;
namespace K = px4_msgs::msg::VehicleCommand_Constants;

namespace {

// MAVLink's magic number that forces a disarm in flight.
constexpr float kForceDisarm = 21196;

// A plan of one piece from t_ns: p + v t + a t^2 / 2 over `span` s.
traj::Trajectory segment(std::int64_t t_ns, const Eigen::Vector3d& p, const Eigen::Vector3d& v,
                         const Eigen::Vector3d& a, double span) {
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(6, 3);
  c.row(0) = p.transpose();
  c.row(1) = v.transpose();
  c.row(2) = 0.5 * a.transpose();
  return traj::Trajectory(t_ns, Eigen::VectorXd::Constant(1, span), c);
}

// A setpoint's NED vector as ENU, `fallback` in each component PX4 would not control (NaN). By
// component: a product with the frame matrix would spread a NaN (0 * NaN) to every axis.
Eigen::Vector3d enu_or(const std::array<float, 3>& ned, const Eigen::Vector3d& fallback) {
  const Eigen::Vector3d enu(ned[1], ned[0], -ned[2]);
  Eigen::Vector3d out = fallback;
  for (int i = 0; i < 3; ++i)
    if (!std::isnan(enu[i])) out[i] = enu[i];
  return out;
}

}  // namespace

std::string problem(const AutopilotParams& p) {
  for (double x : {p.heartbeat_window_s, p.heartbeat_min_hz, p.offboard_loss_s, p.setpoint_span_s, p.land_speed})
    if (!(x > 0) || !std::isfinite(x)) return "every px4.autopilot value must be > 0";
  return "";
}

Autopilot::Autopilot(sim::Vehicle& vehicle, int system_id, double ground_z, const AutopilotParams& params)
    : vehicle_(vehicle),
      system_id_(system_id),
      ground_z_(ground_z),
      params_(params),
      boot_ns_(vehicle_.time_ns()),
      nav_state_(S::NAVIGATION_STATE_AUTO_LOITER),
      intention_(S::NAVIGATION_STATE_AUTO_LOITER),
      nav_ns_(vehicle_.time_ns()) {
  if (const std::string p = problem(params); !p.empty()) throw std::invalid_argument(p);
  if (system_id < 1 || system_id > 255) throw std::invalid_argument("a MAVLink system id is in [1, 255]");
}

bool Autopilot::heartbeat_ok(std::int64_t now_ns) const {
  const std::int64_t from = now_ns - util::to_ns(params_.heartbeat_window_s);
  std::size_t n = 0;
  for (const std::int64_t t : heartbeats_) n += t > from && t <= now_ns;
  // More than min_hz over the window, and none of it a gap longer than a period of min_hz at its end.
  return static_cast<double>(n) > params_.heartbeat_min_hz * params_.heartbeat_window_s &&
         now_ns - last_heartbeat_ns_ <= util::to_ns(1.0 / params_.heartbeat_min_hz);
}

void Autopilot::on_heartbeat(std::int64_t now_ns) {
  ++stats_.heartbeats;
  if (nav_state_ == S::NAVIGATION_STATE_OFFBOARD && last_heartbeat_ns_ >= 0)
    stats_.max_heartbeat_gap_s =
        std::max(stats_.max_heartbeat_gap_s, 1e-9 * static_cast<double>(now_ns - last_heartbeat_ns_));
  last_heartbeat_ns_ = now_ns;
  heartbeats_.push_back(now_ns);
  while (!heartbeats_.empty() && heartbeats_.front() <= now_ns - util::to_ns(params_.heartbeat_window_s))
    heartbeats_.pop_front();
}

void Autopilot::on_setpoint(const px4_msgs::msg::TrajectorySetpoint& m, std::int64_t now_ns) {
  if (!armed_ || nav_state_ != S::NAVIGATION_STATE_OFFBOARD) return;  // PX4 flies setpoints in offboard only
  ++stats_.setpoints;
  if (last_setpoint_ns_ >= 0)
    stats_.setpoint_interval_ms.push_back(1e-6 * static_cast<double>(now_ns - last_setpoint_ns_));
  last_setpoint_ns_ = now_ns;
  vehicle_.advance(now_ns);
  const Eigen::Vector3d p = enu_or(m.position(), vehicle_.estimate().p);
  const Eigen::Vector3d v = enu_or(m.velocity(), Eigen::Vector3d::Zero());
  const Eigen::Vector3d a = enu_or(m.acceleration(), Eigen::Vector3d::Zero());
  if (!std::isnan(m.yaw())) yaw_ = yaw_ned_to_enu(m.yaw());
  vehicle_.set_plan(segment(now_ns, p, v, a, params_.setpoint_span_s));
}

void Autopilot::hold(std::int64_t now_ns) {
  vehicle_.advance(now_ns);
  vehicle_.set_plan(segment(now_ns, vehicle_.estimate().p, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                            params_.setpoint_span_s));
}

void Autopilot::set_mode(std::uint8_t nav_state, std::int64_t now_ns) {
  nav_state_ = intention_ = nav_state;
  nav_ns_ = now_ns;
  failsafe_ = false;
}

Autopilot::Answer Autopilot::on_command(const px4_msgs::msg::VehicleCommand& m, std::int64_t now_ns, std::string* why) {
  if (m.target_system() != 0 && m.target_system() != system_id_) return Answer::NotForUs;
  const auto deny = [&](const char* reason) {
    ++stats_.refused;
    if (why) *why = reason;
    return Answer::Denied;
  };
  switch (m.command()) {
    case K::VEHICLE_CMD_COMPONENT_ARM_DISARM:
      if (m.param1() == 1.0f) {
        if (armed_) return Answer::Accepted;
        if (failsafe_) return deny("arming refused: in a failsafe");
        if (nav_state_ == S::NAVIGATION_STATE_OFFBOARD && !heartbeat_ok(now_ns))
          return deny("arming refused: offboard without a heartbeat");
        if (nav_state_ == S::NAVIGATION_STATE_AUTO_LAND) return deny("arming refused: landing");
        armed_ = true;
        armed_us_ = boot_us(now_ns);
        return Answer::Accepted;
      }
      if (!armed_) return Answer::Accepted;
      if (m.param2() != kForceDisarm) return deny("disarming refused: in flight");
      armed_ = false;
      hold(now_ns);
      return Answer::Accepted;
    case K::VEHICLE_CMD_DO_SET_MODE:
      if (m.param1() != kCustomModeEnabled) return deny("mode refused: not a PX4 custom mode");
      if (m.param2() == kMainModeOffboard) {
        if (!heartbeat_ok(now_ns)) return deny("offboard refused: no heartbeat above the rate over the last window");
        if (nav_state_ != S::NAVIGATION_STATE_OFFBOARD) hold(now_ns);  // until the first setpoint
        set_mode(S::NAVIGATION_STATE_OFFBOARD, now_ns);
        return Answer::Accepted;
      }
      if (m.param2() == kMainModeAuto && m.param3() == kSubModeLoiter) {
        set_mode(S::NAVIGATION_STATE_AUTO_LOITER, now_ns);
        hold(now_ns);
        return Answer::Accepted;
      }
      return deny("mode refused: the emulated PX4 flies offboard and hold only");
    case K::VEHICLE_CMD_NAV_LAND: {
      if (!armed_) return deny("land refused: disarmed");
      set_mode(S::NAVIGATION_STATE_AUTO_LAND, now_ns);
      vehicle_.advance(now_ns);
      const Eigen::Vector3d p = vehicle_.estimate().p;
      const double drop = std::max(p.z() - ground_z_, 1e-3);
      vehicle_.set_plan(segment(now_ns, p, Eigen::Vector3d(0, 0, -params_.land_speed), Eigen::Vector3d::Zero(),
                                drop / params_.land_speed));
      return Answer::Accepted;
    }
    default:
      return deny("unknown command");
  }
}

void Autopilot::advance(std::int64_t now_ns) {
  if (nav_state_ == S::NAVIGATION_STATE_OFFBOARD &&
      now_ns - last_heartbeat_ns_ > util::to_ns(params_.offboard_loss_s)) {
    // Offboard lost: hold, in a failsafe, with the user's intention still offboard.
    nav_state_ = S::NAVIGATION_STATE_AUTO_LOITER;
    nav_ns_ = now_ns;
    failsafe_ = true;
    ++stats_.failsafes;
    hold(now_ns);
  }
  vehicle_.advance(now_ns);
  if (nav_state_ == S::NAVIGATION_STATE_AUTO_LAND && armed_ && vehicle_.estimate().p.z() <= ground_z_ + 0.05)
    armed_ = false;  // landed: PX4 disarms
}

px4_msgs::msg::VehicleOdometry Autopilot::odometry() const {
  const sim::VehicleState e = vehicle_.estimate();
  return from_world({e.p, e.v, yaw_, boot_us(vehicle_.time_ns())});
}

px4_msgs::msg::VehicleStatus Autopilot::status() const {
  px4_msgs::msg::VehicleStatus m;
  m.timestamp(boot_us(vehicle_.time_ns()));
  m.armed_time(armed_ ? armed_us_ : 0);
  m.arming_state(armed_ ? S::ARMING_STATE_ARMED : S::ARMING_STATE_DISARMED);
  m.nav_state_timestamp(boot_us(nav_ns_));
  m.nav_state(nav_state_);
  m.nav_state_user_intention(intention_);
  m.failsafe(failsafe_);
  m.vehicle_type(1);  // rotary wing
  m.system_type(2);   // MAV_TYPE_QUADROTOR
  m.system_id(static_cast<std::uint8_t>(system_id_));
  m.component_id(1);
  m.power_input_valid(true);
  m.pre_flight_checks_pass(!failsafe_);
  return m;
}

}  // namespace dg::px4
