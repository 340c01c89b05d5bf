// cyclone-echo DOMAIN SECONDS DRONE...: subscribes with Cyclone DDS, a second vendor, to dg-ros2's
// mirrors by their ROS 2 names, type names and default QoS (reliable: a best-effort or partitioned
// writer would not match), and prints for SECONDS one line per sample and per writer it discovers.
// Stands in for a ROS 2 node (test_ros2_wire.cpp reads its output).
#include <cstdio>
#include <cstdlib>
#include <string>

#include "nav_msgs/msg/Odometry.h"
#include "nav_msgs/msg/Path.h"
#include "sensor_msgs/msg/PointCloud2.h"
#include "support/cyclone_echo.hpp"
#include "visualization_msgs/msg/MarkerArray.h"

namespace {

void print_odometry(int drone, const void* sample) {
  const auto& m = *static_cast<const nav_msgs_msg_Odometry*>(sample);
  const auto& p = m.pose.pose;
  const auto& v = m.twist.twist.linear;
  std::printf(
      "odom drone=%d sec=%d nanosec=%u frame=%s child=%s x=%.6f y=%.6f z=%.6f qz=%.6f qw=%.6f vx=%.6f "
      "vy=%.6f vz=%.6f\n",
      drone, m.header.stamp.sec, m.header.stamp.nanosec, m.header.frame_id, m.child_frame_id, p.position.x,
      p.position.y, p.position.z, p.orientation.z, p.orientation.w, v.x, v.y, v.z);
}

void print_path(int drone, const void* sample) {
  const auto& m = *static_cast<const nav_msgs_msg_Path*>(sample);
  const auto& poses = m.poses;
  if (poses._length == 0) return;
  std::printf("path drone=%d frame=%s poses=%u first_x=%.6f last_x=%.6f\n", drone, m.header.frame_id, poses._length,
              poses._buffer[0].pose.position.x, poses._buffer[poses._length - 1].pose.position.x);
}

void print_cloud(const void* sample) {
  const auto& m = *static_cast<const sensor_msgs_msg_PointCloud2*>(sample);
  std::string fields;
  for (uint32_t i = 0; i < m.fields._length; ++i) {
    const auto& f = m.fields._buffer[i];
    fields += (i ? "," : "") + std::string(f.name) + ":" + std::to_string(f.offset) + ":" + std::to_string(f.datatype) +
              ":" + std::to_string(f.count);
  }
  std::printf("map frame=%s height=%u width=%u point_step=%u row_step=%u bytes=%u dense=%d fields=%s\n",
              m.header.frame_id, m.height, m.width, m.point_step, m.row_step, m.data._length, m.is_dense ? 1 : 0,
              fields.c_str());
}

void print_markers(const void* sample) {
  const auto& m = *static_cast<const visualization_msgs_msg_MarkerArray*>(sample);
  int slots = 0;
  for (uint32_t i = 0; i < m.markers._length; ++i) slots += std::string(m.markers._buffer[i].ns) == "slots";
  std::printf("formation markers=%u slots=%d\n", m.markers._length, slots);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: cyclone-echo DOMAIN SECONDS DRONE...\n");
    return 2;
  }
  dg::test::CycloneEcho echo("cyclone-echo", std::atoi(argv[1]));
  for (int i = 3; i < argc; ++i) {
    const int drone = std::atoi(argv[i]);
    const std::string prefix = "rt/dg/drone_" + std::to_string(drone);
    echo.subscribe(nav_msgs_msg_Odometry_desc, "nav_msgs::msg::dds_::Odometry_", prefix + "/odom", true,
                   [drone](const void* s) { print_odometry(drone, s); });
    echo.subscribe(nav_msgs_msg_Path_desc, "nav_msgs::msg::dds_::Path_", prefix + "/path", true,
                   [drone](const void* s) { print_path(drone, s); });
  }
  echo.subscribe(sensor_msgs_msg_PointCloud2_desc, "sensor_msgs::msg::dds_::PointCloud2_", "rt/dg/map", true,
                 print_cloud);
  echo.subscribe(visualization_msgs_msg_MarkerArray_desc, "visualization_msgs::msg::dds_::MarkerArray_",
                 "rt/dg/formation", true, print_markers);
  echo.run(std::atof(argv[2]));
  return 0;
}
