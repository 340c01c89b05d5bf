// ROS 2's wire names of every mirror, against the strings a ROS 2 node uses, and the generated types
// registered under those names.
#include <gtest/gtest.h>

#include <stdexcept>

#include "nav_msgs/msg/OdometryPubSubTypes.h"
#include "nav_msgs/msg/PathPubSubTypes.h"
#include "ros2/names.hpp"
#include "sensor_msgs/msg/PointCloud2PubSubTypes.h"
#include "visualization_msgs/msg/MarkerArrayPubSubTypes.h"

using dg::ros2::drone_topic;
using dg::ros2::wire_name;

TEST(Ros2Names, EveryMirroredTopicAndType) {
  struct Case {
    std::string topic, type, wire_topic, wire_type;
  };
  const Case cases[] = {
      {drone_topic(0, "odom"), "nav_msgs/msg/Odometry", "rt/dg/drone_0/odom", "nav_msgs::msg::dds_::Odometry_"},
      {drone_topic(12, "odom"), "nav_msgs/msg/Odometry", "rt/dg/drone_12/odom", "nav_msgs::msg::dds_::Odometry_"},
      {drone_topic(3, "path"), "nav_msgs/msg/Path", "rt/dg/drone_3/path", "nav_msgs::msg::dds_::Path_"},
      {"/dg/map", "sensor_msgs/msg/PointCloud2", "rt/dg/map", "sensor_msgs::msg::dds_::PointCloud2_"},
      {"/dg/formation", "visualization_msgs/msg/MarkerArray", "rt/dg/formation",
       "visualization_msgs::msg::dds_::MarkerArray_"},
  };
  for (const auto& c : cases) {
    const auto w = wire_name(c.topic, c.type);
    EXPECT_EQ(w.topic, c.wire_topic);
    EXPECT_EQ(w.type, c.wire_type);
  }
}

TEST(Ros2Names, GeneratedTypesRegisterUnderTheWireNames) {
  EXPECT_EQ(nav_msgs::msg::OdometryPubSubType().getName(), wire_name("/a", "nav_msgs/msg/Odometry").type);
  EXPECT_EQ(nav_msgs::msg::PathPubSubType().getName(), wire_name("/a", "nav_msgs/msg/Path").type);
  EXPECT_EQ(sensor_msgs::msg::PointCloud2PubSubType().getName(), wire_name("/a", "sensor_msgs/msg/PointCloud2").type);
  EXPECT_EQ(visualization_msgs::msg::MarkerArrayPubSubType().getName(),
            wire_name("/a", "visualization_msgs/msg/MarkerArray").type);
  // Unkeyed, as every ROS 2 message is.
  EXPECT_FALSE(nav_msgs::msg::OdometryPubSubType().m_isGetKeyDefined);
}

TEST(Ros2Names, MalformedNamesAreRefused) {
  for (const char* topic : {"", "/", "dg/map", "/dg/map/"})
    EXPECT_THROW(wire_name(topic, "nav_msgs/msg/Odometry"), std::invalid_argument) << topic;
  for (const char* type : {"", "Odometry", "nav_msgs/Odometry", "nav_msgs/srv/Odometry", "/msg/Odometry",
                           "nav_msgs/msg/", "a/b/msg/Odometry"})
    EXPECT_THROW(wire_name("/dg/map", type), std::invalid_argument) << type;
}
