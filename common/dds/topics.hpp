#pragma once
// The one table of topics (design.md §3): name, message type and QoS. Writers and readers take a Topic,
// never a string, so a topic cannot be published with the wrong type or QoS.
#include <optional>
#include <string>
#include <vector>

namespace dg::dds {

enum class Topic {
  Odometry,             // dg/agent/odom
  Scan,                 // dg/agent/scan
  AgentTrajectory,      // dg/agent/trajectory
  SwarmCloud,           // dg/swarm/cloud
  OccupancyMap,         // dg/map/occupancy
  SwarmEvent,           // dg/swarm/event
  FormationShape,       // dg/formation/shape
  FormationAssignment,  // dg/formation/assignment
  Dvs,                  // dg/guidance/dvs
  MissionGoal,          // dg/mission/goal
  LatencyPing,          // dg/latency/ping (dg-latency only)
  LatencyPong,          // dg/latency/pong (dg-latency only)
};

struct TopicInfo {
  Topic topic;
  const char* name;  // "dg/agent/odom"
  const char* type;  // IDL type name, "dg::msg::Odometry"
  const char* qos;   // for people: "best effort, keep last 1"
  // A drone's odometry and scans concern only the process that flies it, and its plan every planner
  // but only its own vehicle: they travel in a DDS partition per drone ("agent/<id>"), so a reader
  // of some drones (a dg-agent's odometry, a dg-sim's plans) is sent nothing of the others.
  bool per_drone = false;
};

const std::vector<TopicInfo>& topics();
const TopicInfo& info(Topic t);
std::optional<Topic> find_topic(const std::string& name);

}  // namespace dg::dds
