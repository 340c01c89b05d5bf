#pragma once
// The project's messages and states as ROS 2 messages (dg-ros2): frames, stamps and layouts as ROS 2
// tools expect them. Generated types only (fastcdr), no DDS.
//
// Frames: every position is in "world" (ENU, z up, the project's world frame); a drone's body frame
// is "drone_<id>". Stamps are mission time (util/clock.hpp): wall time unless dg-launch scales it.
#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "builtin_interfaces/msg/Time.h"
#include "formation/dvs.hpp"
#include "formation/paas.hpp"
#include "msgs/fwd.hpp"
#include "nav_msgs/msg/Odometry.h"
#include "nav_msgs/msg/Path.h"
#include "sensor_msgs/msg/PointCloud2.h"
#include "traj/trajectory.hpp"
#include "visualization_msgs/msg/MarkerArray.h"

namespace dg::ros2 {

inline const std::string kWorldFrame = "world";
std::string drone_frame(int drone);  // "drone_<id>"

// Mission nanoseconds as seconds and nanoseconds in [0, 1e9), the seconds rounded down (so negative
// times keep a non-negative nanosec). Throws std::out_of_range past int32 seconds (the year 2038).
builtin_interfaces::msg::Time to_time(std::int64_t mission_ns);

// Pose in world, heading the yaw about z; twist in the drone's frame, as ROS 2's Odometry has it
// (the yaw rate is not measured: angular stays 0). Covariances are 0: unknown.
nav_msgs::msg::Odometry to_odometry(const msg::Odometry& m);

// `poses` >= 2 evenly spaced poses over the plan's span, each stamped with its own time, in world.
// Throws std::invalid_argument on an empty or not 3-D trajectory.
nav_msgs::msg::Path to_path(const traj::Trajectory& plan, int poses);

// An unorganised cloud (height 1) of x, y, z float32, little-endian, 12 bytes a point, in world.
sensor_msgs::msg::PointCloud2 to_cloud(const std::vector<Eigen::Vector3d>& points, std::int64_t stamp_ns);

// What RViz shows of the formation, in world: the DVS centre and extent (namespace "dvs") and, with an
// assignment, a sphere per slot (namespace "slots", id = the agent's). A DELETEALL comes first, so
// the slots of drones that left disappear.
visualization_msgs::msg::MarkerArray to_markers(const formation::Dvs& dvs,
                                                const std::optional<formation::Assignment>& assignment,
                                                std::int64_t stamp_ns);

}  // namespace dg::ros2
