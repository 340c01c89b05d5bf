#pragma once
// How a ROS 2 topic and message type are named on the DDS wire (the rmw layer's mangling), so that a
// plain DDS writer shows up in `ros2 topic list`. No DDS here: dg-ros2 and its tests share it.
#include <string>

namespace dg::ros2 {

struct WireName {
  std::string topic;  // "rt/dg/drone_0/odom"
  std::string type;   // "nav_msgs::msg::dds_::Odometry_"
};

// ROS 2's names ("/dg/drone_0/odom", "nav_msgs/msg/Odometry") as DDS sees them. Throws
// std::invalid_argument unless the topic is absolute and the type reads pkg/msg/Type.
WireName wire_name(const std::string& ros_topic, const std::string& ros_type);

// The ROS 2 topic of a drone's mirror: drone_topic(0, "odom") is "/dg/drone_0/odom".
std::string drone_topic(int drone, const std::string& leaf);

}  // namespace dg::ros2
