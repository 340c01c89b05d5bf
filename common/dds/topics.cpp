#include "dds/topics.hpp"

#include <stdexcept>

namespace dg::dds {

const std::vector<TopicInfo>& topics() {
  static const std::vector<TopicInfo> table = {
      {Topic::Odometry, "dg/agent/odom", "dg::msg::Odometry", "best effort, keep last 1, a partition per drone", true},
      {Topic::Scan, "dg/agent/scan", "dg::msg::PointCloud", "best effort, keep last 1, a partition per drone", true},
      {Topic::AgentTrajectory, "dg/agent/trajectory", "dg::msg::AgentTrajectory",
       "reliable, keep last 1, deadline 0.5 s, liveliness automatic with 1 s lease, a partition per drone", true},
      {Topic::SwarmCloud, "dg/swarm/cloud", "dg::msg::PointCloud", "best effort, keep last 1, lifespan 0.3 s"},
      {Topic::OccupancyMap, "dg/map/occupancy", "dg::msg::OccupancyMap",
       "reliable, transient local, keep last 1, asynchronous writer limited to 20 Mbit/s"},
      {Topic::SwarmEvent, "dg/swarm/event", "dg::msg::SwarmEvent", "reliable, transient local, keep all"},
      {Topic::FormationShape, "dg/formation/shape", "dg::msg::FormationShape", "reliable, transient local, keep last 1"},
      {Topic::FormationAssignment, "dg/formation/assignment", "dg::msg::FormationAssignment",
       "reliable, transient local, keep last 1"},
      {Topic::Dvs, "dg/guidance/dvs", "dg::msg::DvsTrajectory", "reliable, transient local, keep last 1"},
      {Topic::MissionGoal, "dg/mission/goal", "dg::msg::MissionGoal", "reliable, transient local, keep last 1"},
      {Topic::LatencyPing, "dg/latency/ping", "dg::msg::PointCloud", "best effort, keep last 1"},
      {Topic::LatencyPong, "dg/latency/pong", "dg::msg::PointCloud", "best effort, keep last 1"},
  };
  return table;
}

const TopicInfo& info(Topic t) {
  for (const auto& i : topics())
    if (i.topic == t) return i;
  throw std::logic_error("topic missing from the table");
}

std::optional<Topic> find_topic(const std::string& name) {
  for (const auto& i : topics())
    if (name == i.name) return i.topic;
  return std::nullopt;
}

}  // namespace dg::dds
