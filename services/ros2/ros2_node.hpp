#pragma once
// dg-ros2's DDS adapter (docs/ros2.md): hears the swarm on the project's topics and mirrors it by ROS 2's
// names, types and default QoS (reliable, volatile, keep last 10, no partition), so that
// `ros2 topic echo` and RViz 2 see it with no bridge:
//   /dg/drone_<id>/odom  nav_msgs/Odometry                dg/agent/odom
//   /dg/drone_<id>/path  nav_msgs/Path                    dg/agent/trajectory, sampled
//   /dg/map              sensor_msgs/PointCloud2          dg/map/occupancy, its occupied voxels' centres
//   /dg/formation        visualization_msgs/MarkerArray   dg/guidance/dvs (and dg/formation/assignment)
// Every tick of `rate_hz` publishes the latest odometry and plan heard of each drone since the last
// tick, a new map, and the formation where the DVS is now: no mirror exceeds the rate per drone, and
// the formation is shown only once a DVS was heard.
namespace dg::ros2_node {

struct Options {
  double rate_hz = 20.0;  // ticks per second
  int path_poses = 50;    // poses of a plan's Path, evenly spaced over its span
};

int run(const Options& options);

}  // namespace dg::ros2_node
