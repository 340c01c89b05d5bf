#include "ros2/names.hpp"

#include <stdexcept>

namespace dg::ros2 {

WireName wire_name(const std::string& ros_topic, const std::string& ros_type) {
  if (ros_topic.size() < 2 || ros_topic.front() != '/' || ros_topic.back() == '/')
    throw std::invalid_argument("ROS 2 topic '" + ros_topic + "' is not an absolute name like /dg/map");
  const auto first = ros_type.find('/');
  const auto last = ros_type.rfind('/');
  if (first == std::string::npos || first == 0 || ros_type.compare(first, last - first + 1, "/msg/") != 0 ||
      last + 1 == ros_type.size())
    throw std::invalid_argument("ROS 2 type '" + ros_type + "' is not a message type like nav_msgs/msg/Odometry");
  return {"rt" + ros_topic, ros_type.substr(0, first) + "::msg::dds_::" + ros_type.substr(last + 1) + "_"};
}

std::string drone_topic(int drone, const std::string& leaf) {
  return "/dg/drone_" + std::to_string(drone) + "/" + leaf;
}

}  // namespace dg::ros2
