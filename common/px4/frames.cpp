#include "px4/frames.hpp"

#include <cmath>

#include "limits/limits.hpp"

namespace dg::px4 {

namespace C = px4_msgs::msg::VehicleOdometry_Constants;

namespace {

// ENU from NED and FLU from FRD as rotations: a vector's coordinates map as above.
const Eigen::Matrix3d& enu_from_ned() {
  static const Eigen::Matrix3d m = (Eigen::Matrix3d() << 0, 1, 0, 1, 0, 0, 0, 0, -1).finished();
  return m;
}
const Eigen::Matrix3d& flu_from_frd() {
  static const Eigen::Matrix3d m = Eigen::Vector3d(1, -1, -1).asDiagonal();
  return m;
}

template <std::size_t N>
bool finite(const std::array<float, N>& a) {
  for (float x : a)
    if (!std::isfinite(x)) return false;
  return true;
}
Eigen::Vector3d vec(const std::array<float, 3>& a) { return {a[0], a[1], a[2]}; }
Eigen::Quaterniond quat(const std::array<float, 4>& q) { return Eigen::Quaterniond(q[0], q[1], q[2], q[3]); }

// The world map of a pose frame: NED to ENU, or FRD to its FLU twin.
const Eigen::Matrix3d& world_map(std::uint8_t pose_frame) {
  return pose_frame == C::POSE_FRAME_NED ? enu_from_ned() : flu_from_frd();
}

}  // namespace

Eigen::Vector3d ned_to_enu(const Eigen::Vector3d& v) { return enu_from_ned() * v; }
Eigen::Vector3d frd_to_flu(const Eigen::Vector3d& v) { return flu_from_frd() * v; }

Eigen::Quaterniond ned_frd_to_enu_flu(const Eigen::Quaterniond& q) {
  // R_enu_flu = R_enu_ned R_ned_frd R_frd_flu; both maps are their own inverses.
  return Eigen::Quaterniond(enu_from_ned() * q.normalized().toRotationMatrix() * flu_from_frd());
}

double wrap_angle(double a) {
  a = std::remainder(a, 2 * M_PI);  // [-pi, pi]
  return a <= -M_PI ? a + 2 * M_PI : a;
}

double yaw_of(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d x = q * Eigen::Vector3d::UnitX();
  return wrap_angle(std::atan2(x.y(), x.x()));
}

double yaw_enu_to_ned(double yaw) { return wrap_angle(M_PI / 2 - yaw); }

std::string problem(const px4_msgs::msg::VehicleOdometry& m) {
  if (m.pose_frame() != C::POSE_FRAME_NED && m.pose_frame() != C::POSE_FRAME_FRD)
    return "pose_frame " + std::to_string(m.pose_frame()) + " is neither NED nor FRD";
  const std::uint8_t vf = m.velocity_frame();
  if (vf != C::VELOCITY_FRAME_BODY_FRD && vf != m.pose_frame())  // the frame numbers of NED and FRD agree
    return "velocity_frame " + std::to_string(vf) + " is neither the pose's world frame nor the body's";
  if (!finite(m.position())) return "position is invalid (NaN)";
  if (!finite(m.velocity())) return "velocity is invalid (NaN)";
  if (!finite(m.q())) return "attitude q is invalid (NaN)";
  const double norm = quat(m.q()).norm();
  if (std::abs(norm - 1.0) > 1e-3) return "attitude q is not a unit quaternion (norm " + std::to_string(norm) + ")";
  if (vec(m.position()).cwiseAbs().maxCoeff() > limits::kMaxCoordinate) return "position is past the coordinate limit";
  if (vec(m.velocity()).norm() > limits::kMaxSpeed) return "velocity is past the speed limit";
  return "";
}

WorldPose to_world(const px4_msgs::msg::VehicleOdometry& m) {
  const Eigen::Matrix3d& w = world_map(m.pose_frame());
  const Eigen::Matrix3d r = quat(m.q()).normalized().toRotationMatrix();  // body FRD in the pose frame
  WorldPose out;
  out.p = w * vec(m.position());
  const Eigen::Vector3d v = vec(m.velocity());
  out.v = w * (m.velocity_frame() == C::VELOCITY_FRAME_BODY_FRD ? Eigen::Vector3d(r * v) : v);
  out.yaw = yaw_of(Eigen::Quaterniond(w * r * flu_from_frd()));
  out.sample_us = m.timestamp_sample();
  return out;
}

px4_msgs::msg::VehicleOdometry from_world(const WorldPose& pose) {
  px4_msgs::msg::VehicleOdometry m;
  m.timestamp(pose.sample_us);
  m.timestamp_sample(pose.sample_us);
  m.pose_frame(C::POSE_FRAME_NED);
  m.velocity_frame(C::VELOCITY_FRAME_NED);
  const Eigen::Vector3d p = enu_to_ned(pose.p), v = enu_to_ned(pose.v);
  m.position({static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())});
  m.velocity({static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())});
  const Eigen::Quaterniond q(Eigen::AngleAxisd(yaw_enu_to_ned(pose.yaw), Eigen::Vector3d::UnitZ()));
  m.q({static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z())});
  const float nan = std::nanf("");
  m.angular_velocity({nan, nan, nan});  // the emulated vehicle has no attitude dynamics
  m.position_variance({nan, nan, nan});
  m.orientation_variance({nan, nan, nan});
  m.velocity_variance({nan, nan, nan});
  return m;
}

}  // namespace dg::px4
