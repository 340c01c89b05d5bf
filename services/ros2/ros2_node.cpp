#include "ros2/ros2_node.hpp"

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <spdlog/spdlog.h>

#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>

#include "AgentTrajectory.h"
#include "DvsTrajectory.h"
#include "FormationAssignment.h"
#include "OccupancyMap.h"
#include "Odometry.h"
#include "dds/node.hpp"
#include "dds/wire_topic.hpp"
#include "map/occupancy_map.hpp"
#include "msgs/convert.hpp"
#include "nav_msgs/msg/OdometryPubSubTypes.h"
#include "nav_msgs/msg/PathPubSubTypes.h"
#include "ros2/convert.hpp"
#include "ros2/names.hpp"
#include "sensor_msgs/msg/PointCloud2PubSubTypes.h"
#include "util/process.hpp"
#include "visualization_msgs/msg/MarkerArrayPubSubTypes.h"

namespace dg::ros2_node {

namespace fdds = eprosima::fastdds::dds;

namespace {

// A writer of one ROS 2 topic. Made here on the participant's Fast DDS handle, not in common/dds:
// that one's topic table, QoS and validation are the project's own, and these foreign types, names
// and ROS 2's QoS concern this process alone.
template <class PubSub>
class Mirror {
 public:
  using Message = typename PubSub::type;

  Mirror(fdds::DomainParticipant* participant, fdds::Publisher* publisher, const std::string& ros_topic,
         const std::string& ros_type)
      : participant_(participant), publisher_(publisher) {
    const ros2::WireName name = ros2::wire_name(ros_topic, ros_type);
    topic_ = dds::wire_topic(*participant, fdds::TypeSupport(new PubSub()), name.topic, name.type, "ROS 2's");
    fdds::DataWriterQos qos = publisher->get_default_datawriter_qos();
    qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    qos.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
    qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    qos.history().depth = 10;
    writer_ = publisher->create_datawriter(topic_, qos);
    if (!writer_) throw std::runtime_error("cannot create writer on " + name.topic);
  }
  ~Mirror() {
    publisher_->delete_datawriter(writer_);
    participant_->delete_topic(topic_);
  }
  Mirror(const Mirror&) = delete;
  Mirror& operator=(const Mirror&) = delete;

  void write(Message& m) { writer_->write(&m); }

 private:
  fdds::DomainParticipant* participant_;
  fdds::Publisher* publisher_;
  fdds::Topic* topic_ = nullptr;
  fdds::DataWriter* writer_ = nullptr;
};

struct DroneMirrors {
  DroneMirrors(fdds::DomainParticipant* participant, fdds::Publisher* publisher, int id)
      : odom(participant, publisher, ros2::drone_topic(id, "odom"), "nav_msgs/msg/Odometry"),
        path(participant, publisher, ros2::drone_topic(id, "path"), "nav_msgs/msg/Path") {}
  Mirror<nav_msgs::msg::OdometryPubSubType> odom;
  Mirror<nav_msgs::msg::PathPubSubType> path;
};

// What the DDS threads hand the loop: the latest of each, taken by the next tick.
struct Heard {
  std::mutex mutex;
  std::map<int, msg::Odometry> odometry;
  std::map<int, traj::Trajectory> plans;
  std::optional<msg::OccupancyMap> map;
  std::optional<traj::Trajectory> dvs;
  std::optional<formation::Assignment> assignment;
};

}  // namespace

int run(const Options& options) {
  // It writes no dg sample, so its sender id is never seen: the other listener's.
  dds::Participant node(dds::NodeOptions("dg-ros2", msg::SENDER_RECORD));
  fdds::DomainParticipant* participant = node.native();
  fdds::Publisher* publisher = participant->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);  // no partition
  if (!publisher) throw std::runtime_error("cannot create the ROS 2 mirrors' publisher");

  Heard heard;
  auto odom = node.reader(dds::topic::Odometry, [&](const msg::Odometry& m) {
    std::lock_guard<std::mutex> lock(heard.mutex);
    heard.odometry[m.agent()] = m;
  });
  auto plans = node.reader(dds::topic::AgentTrajectory, [&](const msg::AgentTrajectory& m) {
    auto plan = msgs::from_msg(m);
    std::lock_guard<std::mutex> lock(heard.mutex);
    heard.plans[m.agent()] = std::move(plan);
  });
  // Decoded by the loop, not on the DDS thread: it takes milliseconds.
  auto maps = node.reader(dds::topic::OccupancyMap, [&](const msg::OccupancyMap& m) {
    std::lock_guard<std::mutex> lock(heard.mutex);
    heard.map = m;
  });
  auto dvs = node.reader(dds::topic::Dvs, [&](const msg::DvsTrajectory& m) {
    auto t = msgs::from_msg(m);
    std::lock_guard<std::mutex> lock(heard.mutex);
    heard.dvs = std::move(t);
  });
  auto assignments = node.reader(dds::topic::FormationAssignment, [&](const msg::FormationAssignment& m) {
    auto a = msgs::from_msg(m);
    std::lock_guard<std::mutex> lock(heard.mutex);
    heard.assignment = std::move(a);
  });

  std::map<int, DroneMirrors> drones;
  Mirror<sensor_msgs::msg::PointCloud2PubSubType> map_mirror(participant, publisher, "/dg/map",
                                                             "sensor_msgs/msg/PointCloud2");
  Mirror<visualization_msgs::msg::MarkerArrayPubSubType> formation_mirror(participant, publisher, "/dg/formation",
                                                                          "visualization_msgs/msg/MarkerArray");
  const auto mirrors_of = [&](int id) -> DroneMirrors& {
    return drones.try_emplace(id, participant, publisher, id).first->second;
  };
  // A sample the conversion refuses (a stamp past ROS 2's int32 seconds, a map that does not decode)
  // is skipped and counted.
  std::uint64_t skipped = 0;
  const auto mirror = [&](const char* what, const auto& publish) {
    try {
      publish();
    } catch (const std::exception& e) {
      if (++skipped <= 10 || skipped % 100 == 0)
        spdlog::warn("{} not mirrored: {} ({} skipped so far)", what, e.what(), skipped);
    }
  };
  spdlog::info("mirroring the swarm for ROS 2 on domain {} ({}) at {} Hz", node.domain(), node.profile(),
               options.rate_hz);

  const auto period = std::chrono::nanoseconds(util::to_ns(1.0 / options.rate_hz));
  while (util::sleep_while_running(period)) {
    std::map<int, msg::Odometry> odometry;
    std::map<int, traj::Trajectory> new_plans;
    std::optional<msg::OccupancyMap> new_map;
    std::optional<traj::Trajectory> dvs_now;
    std::optional<formation::Assignment> assignment;
    {
      std::lock_guard<std::mutex> lock(heard.mutex);
      odometry.swap(heard.odometry);
      new_plans.swap(heard.plans);
      new_map.swap(heard.map);
      dvs_now = heard.dvs;
      assignment = heard.assignment;
    }
    for (const auto& [id, m] : odometry)
      mirror("odometry", [&, id = id, &m = m] {
        auto out = ros2::to_odometry(m);
        mirrors_of(id).odom.write(out);
      });
    for (const auto& [id, plan] : new_plans)
      mirror("plan", [&, id = id, &plan = plan] {
        auto out = ros2::to_path(plan, options.path_poses);
        mirrors_of(id).path.write(out);
      });
    if (new_map)
      mirror("map", [&] {
        auto out = ros2::to_cloud(msgs::from_msg(*new_map).occupied_centres(), new_map->header().stamp_ns());
        map_mirror.write(out);
      });
    if (dvs_now)
      mirror("formation", [&] {
        const std::int64_t now = node.clock().now_ns();
        auto out = ros2::to_markers(formation::dvs_at(*dvs_now, now), assignment, now);
        formation_mirror.write(out);
      });
  }
  spdlog::info(
      "mirrored {} drones; skipped {}; dropped invalid samples: odometry {}, plans {}, maps {}, dvs {}, "
      "assignments {}",
      drones.size(), skipped, odom->dropped(), plans->dropped(), maps->dropped(), dvs->dropped(),
      assignments->dropped());
  return 0;
}

}  // namespace dg::ros2_node
