#include "ros2/convert.hpp"

#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "Odometry.h"
#include "util/clock.hpp"

namespace dg::ros2 {

namespace {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "PointCloud2 data is packed in host order");

geometry_msgs::msg::Point point(const Eigen::Vector3d& p) {
  geometry_msgs::msg::Point out;
  out.x(p.x());
  out.y(p.y());
  out.z(p.z());
  return out;
}

std_msgs::msg::Header header(std::int64_t stamp_ns, const std::string& frame) {
  std_msgs::msg::Header h;
  h.stamp(to_time(stamp_ns));
  h.frame_id(frame);
  return h;
}

visualization_msgs::msg::Marker marker(const std_msgs::msg::Header& h, const std::string& ns, int id, int type) {
  visualization_msgs::msg::Marker m;
  m.header(h);
  m.ns(ns);
  m.id(id);
  m.type(type);
  m.action(visualization_msgs::msg::Marker_Constants::ADD);
  return m;
}

void color(visualization_msgs::msg::Marker& m, float r, float g, float b, float a) {
  m.color().r(r);
  m.color().g(g);
  m.color().b(b);
  m.color().a(a);
}

}  // namespace

std::string drone_frame(int drone) { return "drone_" + std::to_string(drone); }

builtin_interfaces::msg::Time to_time(std::int64_t mission_ns) {
  constexpr std::int64_t kNs = 1'000'000'000;
  std::int64_t sec = mission_ns / kNs;
  std::int64_t nanosec = mission_ns % kNs;
  if (nanosec < 0) {
    --sec;
    nanosec += kNs;
  }
  if (sec < std::numeric_limits<std::int32_t>::min() || sec > std::numeric_limits<std::int32_t>::max())
    throw std::out_of_range("mission time " + std::to_string(mission_ns) + " ns does not fit ROS 2's int32 seconds");
  builtin_interfaces::msg::Time t;
  t.sec(static_cast<std::int32_t>(sec));
  t.nanosec(static_cast<std::uint32_t>(nanosec));
  return t;
}

nav_msgs::msg::Odometry to_odometry(const msg::Odometry& m) {
  nav_msgs::msg::Odometry out;
  out.header(header(m.header().stamp_ns(), kWorldFrame));
  out.child_frame_id(drone_frame(m.agent()));
  auto& pose = out.pose().pose();
  pose.position().x(m.position().x());
  pose.position().y(m.position().y());
  pose.position().z(m.position().z());
  const double c = std::cos(m.yaw()), s = std::sin(m.yaw());
  pose.orientation().z(std::sin(0.5 * m.yaw()));
  pose.orientation().w(std::cos(0.5 * m.yaw()));
  // World velocity turned by -yaw into the body frame.
  const auto& v = m.velocity();
  auto& linear = out.twist().twist().linear();
  linear.x(c * v.x() + s * v.y());
  linear.y(-s * v.x() + c * v.y());
  linear.z(v.z());
  return out;
}

nav_msgs::msg::Path to_path(const traj::Trajectory& plan, int poses) {
  if (plan.empty() || plan.dim() != 3)
    throw std::invalid_argument("to_path: the plan must be a non-empty 3-D trajectory");
  const Eigen::MatrixXd p = plan.sample(poses);
  nav_msgs::msg::Path out;
  out.header(header(plan.t0_ns(), kWorldFrame));
  for (int i = 0; i < p.cols(); ++i) {
    geometry_msgs::msg::PoseStamped ps;
    const double t = plan.duration() * i / (p.cols() - 1);
    ps.header(header(plan.t0_ns() + util::to_ns(t), kWorldFrame));
    ps.pose().position(point(p.col(i)));
    out.poses().push_back(std::move(ps));
  }
  return out;
}

sensor_msgs::msg::PointCloud2 to_cloud(const std::vector<Eigen::Vector3d>& points, std::int64_t stamp_ns) {
  constexpr std::uint32_t kFloat = sizeof(float);
  sensor_msgs::msg::PointCloud2 out;
  out.header(header(stamp_ns, kWorldFrame));
  out.height(1);
  out.width(static_cast<std::uint32_t>(points.size()));
  const char* names[] = {"x", "y", "z"};
  for (std::uint32_t i = 0; i < 3; ++i) {
    sensor_msgs::msg::PointField f;
    f.name(names[i]);
    f.offset(i * kFloat);
    f.datatype(sensor_msgs::msg::PointField_Constants::FLOAT32);
    f.count(1);
    out.fields().push_back(f);
  }
  out.is_bigendian(false);
  out.point_step(3 * kFloat);
  out.row_step(out.point_step() * out.width());
  out.data().resize(out.row_step());
  std::uint8_t* byte = out.data().data();
  for (const auto& p : points) {
    const float xyz[3] = {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
    std::memcpy(byte, xyz, sizeof(xyz));
    byte += sizeof(xyz);
  }
  out.is_dense(true);  // every point is a voxel centre: none is NaN
  return out;
}

visualization_msgs::msg::MarkerArray to_markers(const formation::Dvs& dvs,
                                                const std::optional<formation::Assignment>& assignment,
                                                std::int64_t stamp_ns) {
  using visualization_msgs::msg::Marker_Constants::CYLINDER;
  using visualization_msgs::msg::Marker_Constants::SPHERE;
  const auto h = header(stamp_ns, kWorldFrame);
  visualization_msgs::msg::MarkerArray out;
  auto clear = marker(h, "", 0, SPHERE);
  clear.action(visualization_msgs::msg::Marker_Constants::DELETEALL);
  out.markers().push_back(clear);

  auto centre = marker(h, "dvs", 0, SPHERE);
  centre.pose().position(point(dvs.p_W));
  centre.scale().x(0.2);
  centre.scale().y(0.2);
  centre.scale().z(0.2);
  color(centre, 1.0f, 0.5f, 0.0f, 1.0f);
  out.markers().push_back(centre);
  // The disc the slots' circumscribed radius r spans, stretched by alpha as the slots are.
  auto extent = marker(h, "dvs", 1, CYLINDER);
  extent.pose().position(point(dvs.p_W));
  extent.scale().x(2.0 * dvs.alpha * dvs.r);
  extent.scale().y(2.0 * dvs.r / dvs.alpha);
  extent.scale().z(0.02);
  color(extent, 1.0f, 0.5f, 0.0f, 0.25f);
  out.markers().push_back(extent);

  if (!assignment) return out;
  for (const auto& slot : assignment->slots) {
    if (slot.agent < 0) continue;
    auto sphere = marker(h, "slots", slot.agent, SPHERE);
    sphere.pose().position(point(dvs.slot(slot.offset, assignment->r0)));
    // Half the safe spacing: slots at least l_s apart never overlap.
    const double d = 0.5 * assignment->l_s;
    sphere.scale().x(d);
    sphere.scale().y(d);
    sphere.scale().z(d);
    color(sphere, 0.2f, 0.6f, 1.0f, 0.8f);
    out.markers().push_back(sphere);
  }
  return out;
}

}  // namespace dg::ros2
