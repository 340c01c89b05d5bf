#pragma once
// The one table of topics (design.md §3): name, message type and QoS. Each topic is one line of
// DG_DDS_TOPICS, and everything else is generated from it: the Topic enum, the tags writers and
// readers take (dds::topic::Dvs carries msg::DvsTrajectory, so pairing a topic with another type
// does not compile), and the run-time table that dg-ctl looks names up in.
#include <vector>

#include "msgs/fwd.hpp"

// X(id, message type in dg::msg, topic name, QoS for people, per drone). Per drone: a drone's
// odometry and scans concern only the process that flies it, and its plan every planner but only
// its own vehicle: they travel in a DDS partition per drone ("agent/<id>"), so a reader of some
// drones (a dg-agent's odometry, a dg-sim's plans) is sent nothing of the others.
#define DG_DDS_TOPICS(X)                                                                                           \
  X(Odometry, Odometry, "dg/agent/odom", "best effort, keep last 1, a partition per drone", true)                  \
  X(Scan, PointCloud, "dg/agent/scan", "best effort, keep last 1, a partition per drone", true)                    \
  X(Truth, Odometry, "dg/sim/truth", "best effort, keep last 1, a partition per drone", true)                      \
  X(AgentTrajectory, AgentTrajectory, "dg/agent/trajectory",                                                       \
    "reliable, keep last 1, deadline 0.5 s, liveliness automatic with 1 s lease, a partition per drone", true)     \
  X(SwarmCloud, PointCloud, "dg/swarm/cloud", "best effort, keep last 1, lifespan 0.3 s", false)                   \
  X(OccupancyMap, OccupancyMap, "dg/map/occupancy",                                                                \
    "reliable, transient local, keep last 1, asynchronous writer limited to 20 Mbit/s", false)                     \
  X(SwarmEvent, SwarmEvent, "dg/swarm/event", "reliable, transient local, keep all", false)                        \
  X(FormationShape, FormationShape, "dg/formation/shape", "reliable, transient local, keep last 1", false)         \
  X(FormationAssignment, FormationAssignment, "dg/formation/assignment", "reliable, transient local, keep last 1", \
    false)                                                                                                         \
  X(Dvs, DvsTrajectory, "dg/guidance/dvs", "reliable, transient local, keep last 1", false)                        \
  X(MissionGoal, MissionGoal, "dg/mission/goal", "reliable, transient local, keep last 1", false)                  \
  /* dg-latency only */                                                                                            \
  X(LatencyPing, PointCloud, "dg/latency/ping", "best effort, keep last 1", false)                                 \
  X(LatencyPong, PointCloud, "dg/latency/pong", "best effort, keep last 1", false)

namespace dg::dds {

enum class Topic {
#define DG_DDS_ENUM(id, ...) id,
  DG_DDS_TOPICS(DG_DDS_ENUM)
#undef DG_DDS_ENUM
};

struct TopicInfo {
  Topic topic;
  const char* name;  // "dg/agent/odom"
  const char* type;  // IDL type name, "dg::msg::Odometry"
  const char* qos;   // for people: "best effort, keep last 1"
  bool per_drone;
};

// A topic bound to its message type: what Participant::writer and ::reader take.
template <class M, Topic T>
struct TopicTag {
  using Message = M;
  static constexpr Topic id = T;
};

namespace topic {
#define DG_DDS_TAG(id, message, ...) inline constexpr TopicTag<msg::message, Topic::id> id{};
DG_DDS_TOPICS(DG_DDS_TAG)
#undef DG_DDS_TAG
}  // namespace topic

// Every topic, in the order of DG_DDS_TOPICS.
const std::vector<TopicInfo>& topics();
const TopicInfo& info(Topic t);
template <class M, Topic T>
const TopicInfo& info(TopicTag<M, T>) {
  return info(T);
}

// f(tag) for every topic, in table order: how a topic named at run time gets its message type
// back at compile time (dg-ctl echo).
template <class F>
void for_each_topic(F&& f) {
#define DG_DDS_VISIT(id, ...) f(topic::id);
  DG_DDS_TOPICS(DG_DDS_VISIT)
#undef DG_DDS_VISIT
}

}  // namespace dg::dds
